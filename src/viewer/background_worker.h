// mlsurf viewer: runs a Pipeline on its own thread, so the window stays
// responsive while a reconstruction runs.
#pragma once
#include "pipeline.h"

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <thread>

namespace mlsurf::viewer {

/// \brief Owns a Pipeline and a thread. request() hands it new parameters;
/// the newest request wins: a run in progress is cancelled at its next
/// progress report and the pipeline restarts from the first stage the change
/// affects. take_result() hands finished results to the render thread.
class Background_worker {
 public:
  explicit Background_worker(Point_cloud input);
  ~Background_worker();
  Background_worker(const Background_worker&) = delete;
  Background_worker& operator=(const Background_worker&) = delete;

  void request(const Pipeline_parameters& parameters);
  /// The newest finished result not taken yet, if any.
  std::optional<Pipeline_result> take_result();
  /// Blocks until every request so far has been served (screenshots, tests).
  void wait_idle();

  bool busy() const { return busy_; }
  /// The running stage and its fraction, for the panel.
  std::string progress_text() const;

 private:
  void loop();

  Pipeline pipeline_;
  mutable std::mutex mutex_;
  std::condition_variable wake_, idle_;
  std::optional<Pipeline_parameters> pending_;
  std::optional<Pipeline_result> finished_;
  std::string stage_;
  double fraction_ = 0;
  std::atomic<bool> busy_{false}, stop_{false};
  std::thread thread_;
};

}  // namespace mlsurf::viewer

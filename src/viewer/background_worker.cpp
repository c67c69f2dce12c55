#include "background_worker.h"

#include <mlsurf/error.h>

#include <cstdio>

namespace mlsurf::viewer {

Background_worker::Background_worker(Point_cloud input)
    : pipeline_(std::move(input)), thread_([this] { loop(); }) {}

Background_worker::~Background_worker() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void Background_worker::request(const Pipeline_parameters& parameters) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_ = parameters;
    busy_ = true;
  }
  wake_.notify_all();
}

std::optional<Pipeline_result> Background_worker::take_result() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::optional<Pipeline_result> result = std::move(finished_);
  finished_.reset();
  return result;
}

void Background_worker::wait_idle() {
  std::unique_lock<std::mutex> lock(mutex_);
  idle_.wait(lock, [this] { return !busy_; });
}

std::string Background_worker::progress_text() const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!busy_) return "";
  char text[96];
  std::snprintf(text, sizeof text, "%s %.0f%%", stage_.c_str(), 100 * fraction_);
  return text;
}

void Background_worker::loop() {
  for (;;) {
    Pipeline_parameters parameters;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return stop_ || pending_; });
      if (stop_) return;
      parameters = *pending_;
      pending_.reset();
      stage_ = "starting";
      fraction_ = 0;
    }
    // Cancel as soon as a newer request (or shutdown) arrives.
    const Progress progress = [this](const std::string& stage, double fraction) {
      std::lock_guard<std::mutex> lock(mutex_);
      stage_ = stage;
      fraction_ = fraction;
      return !pending_ && !stop_;
    };
    try {
      Pipeline_result result = pipeline_.run(parameters, progress);
      std::lock_guard<std::mutex> lock(mutex_);
      finished_ = std::move(result);
    } catch (const Cancelled&) {
      // a newer request is pending; it runs next
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!pending_) {
        busy_ = false;
        idle_.notify_all();
      }
    }
  }
}

}  // namespace mlsurf::viewer

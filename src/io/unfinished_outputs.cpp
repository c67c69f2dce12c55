// A fixed table of the paths of unfinished outputs, read by signal handlers:
// no allocation and no locks on the handler's side, only atomics and
// unlink(), which are async-signal-safe.
#include <mlsurf/io.h>

#include <mlsurf/internal/unfinished_outputs.h>

#include <atomic>
#include <csignal>
#include <cstring>
#include <unistd.h>

namespace mlsurf {

namespace {

constexpr int slot_count = 64;         // writes in progress at once (one per thread is typical)
constexpr std::size_t path_room = 4096;  // PATH_MAX on Linux
enum State : int { free_slot = 0, writing_path = 1, registered = 2 };
struct Slot {
  std::atomic<int> state{free_slot};
  char path[path_room];
};
Slot slots[slot_count];

extern "C" void remove_outputs_and_die(int signal_number) {
  remove_unfinished_outputs();
  std::signal(signal_number, SIG_DFL);  // then end as the signal would have
  std::raise(signal_number);
}

}  // namespace

namespace internal {

Unfinished_output::Unfinished_output(const std::string& path) : slot_(-1) {
  if (path.size() >= path_room) return;
  for (int i = 0; i < slot_count; ++i) {
    int expected = free_slot;
    if (!slots[i].state.compare_exchange_strong(expected, writing_path)) continue;
    std::memcpy(slots[i].path, path.c_str(), path.size() + 1);
    slots[i].state.store(registered, std::memory_order_release);
    slot_ = i;
    return;
  }
}

Unfinished_output::~Unfinished_output() {
  if (slot_ >= 0) slots[slot_].state.store(free_slot, std::memory_order_release);
}

}  // namespace internal

void remove_unfinished_outputs() noexcept {
  for (Slot& slot : slots)
    if (slot.state.load(std::memory_order_acquire) == registered) ::unlink(slot.path);
}

void remove_unfinished_outputs_on_signals() {
  struct sigaction action {};
  action.sa_handler = remove_outputs_and_die;
  sigemptyset(&action.sa_mask);
  for (int signal_number : {SIGINT, SIGTERM, SIGHUP}) ::sigaction(signal_number, &action, nullptr);
}

}  // namespace mlsurf

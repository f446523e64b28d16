#pragma once
// Ctrl-C and SIGTERM for the long batch commands (compare, tune): the first signal sets
// g_stop, the command lets the work in flight finish and leaves only whole files, so
// `--resume` can pick up from there; a second one kills at once.
#include <atomic>
#include <csignal>

namespace game {

// Set by SIGINT/SIGTERM: the batch stops taking runs, lets the ones in flight finish and
// leaves only complete files, so `--resume` can pick up from there.
inline std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler needs a lock-free flag");

extern "C" inline void onStopSignal(int) { g_stop.store(true); }

// Installs the handlers for the duration of the batch and puts the old ones back.
class StopSignals {
 public:
  StopSignals() {
    g_stop.store(false);
    struct sigaction sa {};
    sa.sa_handler = onStopSignal;
    sigemptyset(&sa.sa_mask);
    // One-shot: a second Ctrl-C kills at once (files are still whole: they appear by rename).
    sa.sa_flags = SA_RESETHAND;
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ {}, old_term_ {};
};

}  // namespace game

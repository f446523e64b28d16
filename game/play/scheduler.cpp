#include "game/play/scheduler.h"

#include <algorithm>
#include <cmath>

namespace game::play {

RealTimeScheduler::RealTimeScheduler(const SchedulerSettings& settings)
    : settings_(settings),
      max_ticks_(std::max(1LL, (long long)std::floor(settings.max_catch_up_s / settings.step_s + 1e-9))) {}

FramePlan RealTimeScheduler::frame(double wall_dt_s) {
  FramePlan p;
  if (paused_) return p;
  owed_s_ += std::max(0.0, wall_dt_s);
  // The small epsilon keeps 0.001 + 0.001 + … from losing a tick to rounding.
  const long long due = (long long)std::floor(owed_s_ / settings_.step_s + 1e-9);
  p.ticks = std::min(due, max_ticks_);
  p.ticks_dropped = due - p.ticks;
  p.behind = p.ticks_dropped > 0;
  owed_s_ -= double(due) * settings_.step_s;  // dropped ticks are forgiven, not owed
  owed_s_ = std::max(0.0, owed_s_);
  ticks_run_ += p.ticks;
  ticks_dropped_ += p.ticks_dropped;
  return p;
}

void RealTimeScheduler::setPaused(bool paused) {
  paused_ = paused;
  owed_s_ = 0;  // resuming starts afresh: the paused time is not owed
}

}  // namespace game::play

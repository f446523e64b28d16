#pragma once
// The real-time scheduler of `esplab play`: the physics runs its fixed tick against the wall
// clock, the renderer draws at the display rate. Each frame the loop tells it how much wall time
// passed; it answers how many ticks to run so simulated time keeps up with real time. A frame
// that took too long (a slow draw, the machine busy) is caught up in one bounded burst; beyond
// the bound the debt is dropped, the simulation falls behind real time, and the frame says so
// (the HUD shows it). Pure: no clock inside, so it is tested with made-up frame times.
namespace game::play {

struct SchedulerSettings {
  double step_s = 0.001;         // physics tick [s], > 0
  double max_catch_up_s = 0.05;  // at most this much simulated time is run per frame [s], >= step
};

struct FramePlan {
  long long ticks = 0;          // ticks to run this frame
  long long ticks_dropped = 0;  // ticks owed beyond the cap, dropped: the run fell behind
  bool behind = false;          // ticks_dropped > 0
};

class RealTimeScheduler {
 public:
  explicit RealTimeScheduler(const SchedulerSettings& settings = {});
  // Wall time since the previous frame [s] (negative counts as 0). While paused, no ticks are
  // planned and no debt builds up.
  FramePlan frame(double wall_dt_s);
  void setPaused(bool paused);
  bool paused() const { return paused_; }
  long long ticksRun() const { return ticks_run_; }
  long long ticksDropped() const { return ticks_dropped_; }
  // Wall time not yet covered by ticks (always less than one step after a frame) [s].
  double owed_s() const { return owed_s_; }

 private:
  SchedulerSettings settings_;
  long long max_ticks_;
  double owed_s_ = 0;
  bool paused_ = false;
  long long ticks_run_ = 0, ticks_dropped_ = 0;
};

}  // namespace game::play

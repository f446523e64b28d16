// The real-time scheduler (game/play/scheduler.cpp) with made-up frame times: ticks per frame,
// the catch-up cap, the behind flag and pause. Pure arithmetic, no clock.
#include <gtest/gtest.h>

#include "game/play/scheduler.h"

namespace game::play {
namespace {

TEST(RealTimeScheduler, RunsOneTickPerStepOfWallTime) {
  RealTimeScheduler s({0.001, 0.05});
  EXPECT_EQ(s.frame(0.0167).ticks, 16);  // 60 Hz display: 16 ticks, 0.7 ms owed
  EXPECT_EQ(s.frame(0.0167).ticks, 17);  // the owed time adds up
  EXPECT_EQ(s.frame(0.0166).ticks, 17);
  EXPECT_EQ(s.ticksRun(), 50);  // 50 ms of wall time, 50 ticks: simulated time keeps up
  EXPECT_LT(s.owed_s(), 0.001);
  EXPECT_EQ(s.ticksDropped(), 0);
}

TEST(RealTimeScheduler, ManySmallFramesLoseNothing) {
  RealTimeScheduler s({0.001, 0.05});
  long long ticks = 0;
  for (int i = 0; i < 10000; ++i) ticks += s.frame(0.0001).ticks;  // 1 s at 10 kHz frames
  EXPECT_NEAR(double(ticks), 1000.0, 1.0);
}

TEST(RealTimeScheduler, CatchUpIsCappedAndTheRestDropped) {
  RealTimeScheduler s({0.001, 0.05});
  const FramePlan slow = s.frame(0.200);  // a 200 ms hitch
  EXPECT_EQ(slow.ticks, 50);  // at most 50 ms of physics in one frame
  EXPECT_EQ(slow.ticks_dropped, 150);
  EXPECT_TRUE(slow.behind);
  // The dropped debt is forgiven: the next normal frame runs normally.
  const FramePlan next = s.frame(0.016);
  EXPECT_EQ(next.ticks, 16);
  EXPECT_FALSE(next.behind);
  EXPECT_EQ(s.ticksDropped(), 150);
}

TEST(RealTimeScheduler, AFrameAtTheCapIsNotBehind) {
  RealTimeScheduler s({0.001, 0.05});
  const FramePlan p = s.frame(0.050);
  EXPECT_EQ(p.ticks, 50);
  EXPECT_FALSE(p.behind);
}

TEST(RealTimeScheduler, PauseRunsNothingAndOwesNothing) {
  RealTimeScheduler s({0.001, 0.05});
  s.frame(0.0105);
  s.setPaused(true);
  EXPECT_EQ(s.frame(1.0).ticks, 0);
  EXPECT_FALSE(s.frame(1.0).behind);
  s.setPaused(false);
  EXPECT_EQ(s.frame(0.010).ticks, 10);  // the paused seconds are not caught up
  EXPECT_EQ(s.ticksDropped(), 0);
}

TEST(RealTimeScheduler, NegativeFrameTimeRunsNothing) {
  RealTimeScheduler s({0.001, 0.05});
  EXPECT_EQ(s.frame(-0.5).ticks, 0);
}

}  // namespace
}  // namespace game::play

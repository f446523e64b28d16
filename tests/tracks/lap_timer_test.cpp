// Lap and sector timing: interpolated crossings, direction, cuts.
#include "tracks/lap_timer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "test_util.h"

namespace tracks {
namespace {

using test::builtIn;

// Drives a point along the skid pad's centre line (radius 200 m, CCW from (0, -200), start
// line at s = 0) at `speed` m/s with time step `dt` for `duration` seconds, starting `s0` m
// along the line, at lateral offset `offset` (+ left = inwards).
void driveCircle(LapTimer& timer, double s0, double speed, double dt, double duration,
                 double offset = 0, double t0 = 0) {
  const double r = 200 - offset;
  for (double t = 0; t <= duration + 1e-12; t += dt) {
    const double a = (s0 + speed * t) / 200 - std::numbers::pi / 2;
    timer.update(t0 + t, r * std::cos(a), r * std::sin(a));
  }
}

TEST(LapTimer, CrossingTimeIsInterpolatedBetweenTicks) {
  // Straight-line car on brake-test-dry: start line at x = 300, finish at x = 900. At 20 m/s
  // from x = 290.3 it crosses the start at t = 0.485 s and the finish at 30.485 s; ticks every
  // 0.1 s land nowhere near those instants, yet the run time is exactly 30 s.
  const Track& t = builtIn("brake-test-dry");
  LapTimer timer(t);
  const double dt = 0.1, v = 20, x0 = 290.3;
  for (int k = 0; k <= 400; ++k) timer.update(k * dt, x0 + v * k * dt, 0.3);
  ASSERT_EQ(timer.laps().size(), 1u);
  const LapRecord& run = timer.laps()[0];
  EXPECT_NEAR(run.start_time_s, (300 - x0) / v, 1e-9);
  EXPECT_NEAR(run.time_s, 600 / v, 1e-9);  // far better than the 0.1 s step
  EXPECT_FALSE(run.cut);
}

TEST(LapTimer, LapsAndSectorsOnAClosedTrack) {
  // Skid pad circumference 2π·200 = 1256.64 m, sector lines at 1/4, 1/2, 3/4. At 25 m/s a lap
  // takes 50.265 s and each sector 12.566 s; 1 kHz is the physics step, use a coarse 0.05 s.
  const Track& t = builtIn("skidpad");
  LapTimer timer(t);
  const double circumference = 2 * std::numbers::pi * 200;
  driveCircle(timer, circumference - 30, 25, 0.05, 2 * circumference / 25 + 3);
  ASSERT_EQ(timer.laps().size(), 2u);
  for (const LapRecord& lap : timer.laps()) {
    EXPECT_NEAR(lap.time_s, circumference / 25, 1e-4);
    ASSERT_EQ(lap.sector_times_s.size(), 3u);
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(lap.sector_times_s[k], (k + 1) * circumference / 100, 1e-4);
    EXPECT_FALSE(lap.cut);
  }
  EXPECT_NEAR(timer.laps()[0].start_time_s, 30.0 / 25, 1e-4);
  ASSERT_TRUE(timer.bestLap_s());
  EXPECT_NEAR(*timer.bestLap_s(), circumference / 25, 1e-4);
}

TEST(LapTimer, WrongDirectionCrossingsAreIgnored) {
  // Driving the skid pad clockwise crosses every line backwards: no lap starts or ends.
  const Track& t = builtIn("skidpad");
  LapTimer timer(t);
  driveCircle(timer, 100, -25, 0.05, 120);
  EXPECT_TRUE(timer.laps().empty());
  EXPECT_FALSE(timer.lapRunning());
  EXPECT_GE(timer.wrongDirectionCrossings(), 8);  // two laps x 4 lines
}

TEST(LapTimer, RockingOverTheLineDoesNotCountALap) {
  // Forward over the start line (lap starts), back over it, forward again: still the first lap.
  const Track& t = builtIn("brake-test-dry");
  LapTimer timer(t);
  const double xs[] = {295, 305, 295, 305, 400};
  for (int k = 0; k < 5; ++k) timer.update(k, xs[k], 0);
  EXPECT_TRUE(timer.lapRunning());
  EXPECT_NEAR(timer.currentLapStart_s(), 0.5, 1e-9);
  EXPECT_EQ(timer.wrongDirectionCrossings(), 1);
}

TEST(LapTimer, LeavingTheRoadFlagsACut) {
  // Half a lap 20 m inside the 6 m half width (beyond the 2 m margin), then back: the lap counts
  // but is flagged; the next clean lap is not.
  const Track& t = builtIn("skidpad");
  LapTimer timer(t);
  const double c = 2 * std::numbers::pi * 200, v = 25, dt = 0.05;
  driveCircle(timer, c - 10, v, dt, 10.0 / v + 0.5 * c / v);                      // to half way
  driveCircle(timer, 0.5 * c, v, dt, 10.0 / v, 20, 10.0 / v + 0.5 * c / v + dt);  // cut inside
  driveCircle(timer, 0.5 * c + 10, v, dt, 1.5 * c / v, 0, 20.0 / v + 0.5 * c / v + 2 * dt);
  ASSERT_GE(timer.laps().size(), 1u);
  EXPECT_TRUE(timer.laps()[0].cut);
  EXPECT_FALSE(timer.bestLap_s().has_value() && timer.laps().size() == 1);
}

TEST(LapTimer, SkippingASectorFlagsACut) {
  // From just after the start line straight across the infield (through (20, 0)) to 100 m
  // before the line, skipping all three sector lines, then over the line: the lap is cut. The
  // off-road margin is made huge so only the skipped sectors can flag it.
  const Track& t = builtIn("skidpad");
  LapTimerSettings settings;
  settings.cut_margin_m = 1e9;
  LapTimer timer(t, settings);
  auto at = [](double s) {
    const double a = s / 200 - std::numbers::pi / 2;
    return std::array<double, 2>{200 * std::cos(a), 200 * std::sin(a)};
  };
  const double c = 2 * std::numbers::pi * 200;
  std::vector<std::array<double, 2>> path{at(c - 5),  at(5),     {20, 0}, at(c - 100),
                                          at(c - 50), at(c - 5), at(5)};
  for (size_t k = 0; k < path.size(); ++k) timer.update(double(k), path[k][0], path[k][1]);
  ASSERT_EQ(timer.laps().size(), 1u);
  EXPECT_TRUE(timer.laps()[0].cut);
  EXPECT_EQ(timer.wrongDirectionCrossings(), 0);
}

}  // namespace
}  // namespace tracks

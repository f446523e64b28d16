// The closed-course manoeuvres: skid pad (game/manoeuvres/skidpad.cpp) and race
// (game/manoeuvres/race.cpp).
#include <gtest/gtest.h>

#include <cmath>

#include "common/units.h"
#include "game/manoeuvres/manoeuvre.h"

namespace {

game::TrackLibrary& library() {
  static game::TrackLibrary l;
  return l;
}

// One lap of the 200 m circle, then a stop: the distance is at least the circle's length
// 2π · 200 m, and the steady lateral acceleration stays within μ g (reference.md: at most about
// μ g; 0.4 on the snow pad) with 5 % for the load-sensitive tyre.
TEST(Skidpad, CompletesTheLapWithinTheFrictionLimit) {
  game::RunSettings s;
  s.manoeuvre = "skidpad";
  s.mode = "race-low";
  s.telemetry_hz = 0;
  const game::RunResult r = game::runManoeuvre(s, library());
  ASSERT_TRUE(r.completed) << r.failure;
  EXPECT_TRUE(r.results["lap_completed"].get<bool>());
  EXPECT_GE(r.distance_m, 2 * M_PI * 200);
  EXPECT_LT(r.metrics.lat_accel_max_mps2, 1.05 * 0.4 * units::kGravity_mps2);
}

// --laps N drives N timed laps; the result is the best clean one and the run is done after the
// N-th line crossing.
TEST(Race, DrivesTheLapsAskedFor) {
  game::RunSettings s;
  s.manoeuvre = "race";
  s.mode = "race";
  s.aggressiveness = 0.95;
  s.laps = 2;
  s.telemetry_hz = 0;
  const game::RunResult r = game::runManoeuvre(s, library());
  ASSERT_TRUE(r.completed) << r.failure;
  ASSERT_EQ(r.laps_s.size(), 2u);
  const double best = std::min(r.laps_s[0], r.laps_s[1]);
  EXPECT_DOUBLE_EQ(r.results["lap_time_s"].get<double>(), best);
  // The second lap starts flying, the first from the 60 km/h roll to the line: neither is a
  // lap of a different track (README: about 91 s for the careful driver).
  EXPECT_NEAR(r.laps_s[0], r.laps_s[1], 2.0);
  // Each run carries the quasi-steady-state bound of its line: a point mass with the car's
  // measured envelope is faster than any driven lap (the careful driver: 1.12 × the bound, 81 s),
  // and the ratio is lap / bound.
  const double qss = r.results["qss_lap_s"].get<double>();
  EXPECT_GT(qss, 60.0);
  EXPECT_LT(qss, best);
  EXPECT_DOUBLE_EQ(r.results["lap_ratio_to_qss"].get<double>(), best / qss);
}

}  // namespace

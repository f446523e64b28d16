// `esplab bench`'s per-part breakdown (game/manoeuvres/bench.cpp, physics/step_profile.h): timing a
// run part by part must not change the run, and the parts must account for the ticks they time.
#include <gtest/gtest.h>

#include "game/manoeuvres/bench.h"
#include "game/manoeuvres/manoeuvres.h"
#include "game/manoeuvres/track_library.h"

namespace game {
namespace {

TEST(Bench, TimingEveryPartLeavesTheRunBitIdentical) {
  TrackLibrary library;
  RunSettings rs;
  rs.manoeuvre = "brake";
  rs.mode = "abs";
  const RunResult plain = runManoeuvre(rs, library);
  physics::StepProfile profile;
  rs.profile = &profile;
  const RunResult timed = runManoeuvre(rs, library);
  EXPECT_EQ(timed.state_hash, plain.state_hash);
  EXPECT_EQ(timed.distance_m, plain.distance_m);
  // Every tick the simulation ran was timed, and every part that runs each tick took some time.
  EXPECT_EQ(double(profile.ticks) * rs.step_s, timed.simulated_s);
  for (double t : {profile.driver_s, profile.esp_s, profile.rays_s, profile.suspension_s, profile.tyres_s,
                   profile.wheels_s, profile.state_s, profile.bookkeeping_s})
    EXPECT_GT(t, 0);
  EXPECT_GT(profile.world_step_s, profile.rays_s + profile.tyres_s);
  // The parts are pieces of the run's own wall time.
  const double parts = profile.driver_s + profile.esp_s + profile.world_step_s + profile.bookkeeping_s;
  EXPECT_LT(parts, timed.wall_s - timed.setup_s);
}

}  // namespace
}  // namespace game

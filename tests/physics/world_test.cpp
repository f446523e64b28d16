#include "physics/world.h"

#include <gtest/gtest.h>

#include "tracks/track_loader.h"

// Issue 3: "A ray hit returns the surface of the cell under it, including on the split-μ
// boundary". split-mu has ice (μ 0.1) on the left (y > 0) and dry asphalt on the right.
TEST(World, RayHitReportsTheSurfaceOnBothSidesOfTheSplitMuLine) {
  const tracks::Track track = tracks::loadTrack("split-mu");
  physics::World world(track);
  btVehicleRaycaster::btVehicleRaycasterResult hit;
  for (double y : {0.3, 0.01}) {
    ASSERT_NE(world.raycaster().castRay(btVector3(400, y, 2), btVector3(400, y, -2), hit), nullptr);
    EXPECT_EQ(world.raycaster().lastHit().surface, tracks::Surface::Ice) << "y " << y;
    EXPECT_NEAR(world.raycaster().lastHit().mu, 0.1, 1e-12);
  }
  for (double y : {-0.3, -0.01}) {
    ASSERT_NE(world.raycaster().castRay(btVector3(400, y, 2), btVector3(400, y, -2), hit), nullptr);
    EXPECT_EQ(world.raycaster().lastHit().surface, tracks::Surface::DryAsphalt) << "y " << y;
  }
  // The hit lies on the terrain and its normal is the smooth one (flat here: straight up).
  EXPECT_NEAR(hit.m_hitPointInWorld.z(), track.heightAt(400, -0.01), 1e-3);
  EXPECT_NEAR(hit.m_hitNormalInWorld.z(), 1.0, 1e-6);
}

// Cones are real bodies: left alone (even awake) they stay standing and count as not hit.
TEST(World, UntouchedConesStayStanding) {
  const tracks::Track track = tracks::loadTrack("lane-change");
  physics::World world(track);
  auto& objects = world.dynamics().getCollisionObjectArray();
  for (int i = 0; i < objects.size(); ++i)
    if (!objects[i]->isStaticObject()) objects[i]->activate(true);
  for (int n = 0; n < 2000; ++n) world.step();
  EXPECT_EQ(world.conesHit(), 0);
  EXPECT_EQ(world.conePositions().size(), track.cones().size());
}

#include "render/scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "tracks/track_loader.h"

namespace render {
namespace {

// Loading and building a track takes a moment: once per test program.
const tracks::Track& track(const char* name) {
  static std::map<std::string, tracks::Track> cache;
  auto it = cache.find(name);
  if (it == cache.end()) it = cache.emplace(name, tracks::loadTrack(name)).first;
  return it->second;
}

TEST(Scene, TerrainVertexHeightsAreTheTracksHeights) {
  const tracks::Track& t = track("race");
  const Scene scene(t);
  const Mesh& m = scene.terrain();
  ASSERT_FALSE(m.vertices.empty());
  // Vertices sit on height samples, so bilinear heightAt returns the sample itself (float
  // storage: within 1 mm on a track a few tens of metres high).
  double worst = 0;
  for (size_t i = 0; i < m.vertices.size(); i += 97) {
    const Vertex& v = m.vertices[i];
    worst = std::max(worst, std::abs(v.z - t.heightAt(v.x, v.y)));
  }
  EXPECT_LT(worst, 1e-3);
  const auto n = t.normalAt(m.vertices[5000].x, m.vertices[5000].y);
  EXPECT_NEAR(m.vertices[5000].nz, n[2], 1e-5);
}

TEST(Scene, TerrainIsDecimatedToTheVertexBudgetAndChunkedWithCoarserLevels) {
  const tracks::Track& t = track("race");
  SceneSettings st;
  st.max_terrain_vertices = 50000;
  const Scene scene(t, st);
  EXPECT_LE(scene.terrain().vertices.size(), size_t(1.1 * st.max_terrain_vertices));
  EXPECT_GT(scene.terrainStep(), 1);
  const auto& chunks = scene.terrain().chunks;
  ASSERT_GT(chunks.size(), 10u);
  size_t full = 0;  // blocks with every coarser level (edge blocks may be too small for some)
  for (const MeshChunk& c : chunks) {
    ASSERT_FALSE(c.lods.empty());
    ASSERT_LE(c.lods.size(), size_t(st.terrain_lod_levels));
    // Every 2nd, 4th, ... vertex: each level has fewer triangles than the one before.
    for (size_t k = 0; k < c.lods.size(); ++k)
      EXPECT_LT(c.lods[k][1], k == 0 ? c.index_count : c.lods[k - 1][1]);
    full += c.lods.size() == size_t(st.terrain_lod_levels);
    EXPECT_LE(c.min[2], c.max[2]);
  }
  EXPECT_GT(full, chunks.size() / 2);
}

TEST(Scene, SnowIsWhiteishAndAsphaltGrey) {
  const Scene snow(track("skidpad"));  // packed snow on and off the road
  for (size_t i = 0; i < snow.terrain().vertices.size(); i += 101) {
    const Vertex& v = snow.terrain().vertices[i];
    EXPECT_GT(v.r, 180);
    EXPECT_GT(v.b, 200);
  }
  const tracks::Track flat = tracks::Track::flat(100, 1.0, 2.0);  // dry asphalt
  const Scene asphalt(flat);
  const Vertex& v = asphalt.terrain().vertices[10];
  EXPECT_NEAR(v.r, v.g, 6);
  EXPECT_NEAR(v.g, v.b, 10);
  EXPECT_GT(v.r, 60);
  EXPECT_LT(v.r, 120);
}

TEST(Scene, RaceTrackHasGrassBesideTheRoadRedAndWhiteKerbsAndAChequeredStartLine) {
  const tracks::Track& t = track("race");
  const Scene scene(t);
  int grass = 0;
  for (const Vertex& v : scene.terrain().vertices) grass += v.g > v.r + 40 && v.g > v.b + 40;
  EXPECT_GT(grass, int(scene.terrain().vertices.size() / 2));
  int red = 0, white = 0, black = 0;
  for (const Vertex& v : scene.overlay().vertices) {
    red += v.r > 180 && v.g < 40;
    white += v.r > 230 && v.g > 230 && v.b > 230;
    black += v.r < 20 && v.g < 20 && v.b < 20;
  }
  // Kerbs both sides over ~3 km in 2 m blocks (four vertices each), plus lines and chequer.
  EXPECT_GT(red, 2000);
  EXPECT_GT(white, 2000);
  EXPECT_GT(black, 20);  // the start/finish chequer's black squares
  // The road ribbon follows the ground (plus its lift).
  const Vertex& r = scene.overlay().vertices[100];
  EXPECT_NEAR(r.z, t.heightAt(r.x, r.y) + scene.settings().road_lift_m, 2e-3);
}

TEST(Scene, ConesStandWhereTheTrackPutsThemAndTheModelHasTheirHeight) {
  const tracks::Track& t = track("lane-change");
  const Scene scene(t);
  ASSERT_EQ(scene.standingCones().size(), t.cones().size());
  ASSERT_FALSE(t.cones().empty());
  EXPECT_NEAR(scene.standingCones()[0][0], t.cones()[0].x_m, 1e-9);
  float top = 0;
  for (const Vertex& v : scene.coneModel().vertices) top = std::max(top, v.z);
  EXPECT_NEAR(top, t.cones()[0].height_m, 1e-5);
}

TEST(Scene, CameraPostsLineTheTrack) {
  const tracks::Track& t = track("race");
  const Scene scene(t);
  const double expected = t.length_m() / scene.settings().camera_post_spacing_m;
  EXPECT_NEAR(double(scene.cameraPosts().size()), expected, 2);
  for (const CameraPost& p : scene.cameraPosts())
    EXPECT_NEAR(p.position_m[2] - t.heightAt(p.position_m[0], p.position_m[1]),
                scene.settings().camera_post_height_m, 1e-6);
}

}  // namespace
}  // namespace render

#pragma once
// The static part of a frame, built once from a tracks::Track: terrain mesh coloured by the
// surface map and shaded from the smooth normal, the road ribbon with kerbs, edge and centre
// lines, start/finish and sector lines, the cone model and the trackside camera posts.
// Pure CPU data: tests check it without GL.
#include <array>
#include <vector>

#include "render/mesh.h"
#include "tracks/track.h"

namespace render {

struct SceneSettings {
  int max_terrain_vertices = 200000;   // terrain grid is decimated to at most this many [-]
  int terrain_chunk_cells = 16;        // terrain culling blocks, cells of the decimated grid [-]
  int terrain_lod_levels = 4;          // coarser versions per block: every 2nd, 4th, ... vertex [-]
  int road_chunk_rows = 25;            // road culling blocks, ribbon rows [-]
  double road_row_spacing_m = 2.0;     // road ribbon rows along the centre line [m]
  double road_column_spacing_m = 3.0;  // road ribbon columns across the road, at most [m]
  double overlay_lift_m = 0.03;        // road, kerbs and lines above the terrain [m]
  double road_lift_m = 0.015;          // road ribbon above the terrain [m]
  double edge_line_width_m = 0.20;     // white edge line [m]
  double edge_line_inset_m = 0.15;     // edge line's outer side inside the road edge [m]
  double centre_dash_m = 3.0;          // centre line dash length [m]
  double centre_gap_m = 6.0;           // gap between dashes [m]
  double centre_line_width_m = 0.15;   // [m]
  double kerb_block_m = 2.0;           // length of one red or white kerb block [m]
  double timing_line_width_m = 0.6;    // sector lines [m]; start/finish is a 2-row chequer
  double camera_post_spacing_m = 150;  // trackside cameras along the centre line [m]
  double camera_post_offset_m = 10;    // beyond the left road edge (+ kerb) [m]
  double camera_post_height_m = 3.5;   // above the ground [m]
  Rgb dry_asphalt{0.34f, 0.34f, 0.36f};
  Rgb wet_asphalt{0.17f, 0.18f, 0.21f};
  Rgb packed_snow{0.76f, 0.78f, 0.84f};
  Rgb ice{0.66f, 0.80f, 0.90f};
  Rgb grass{0.28f, 0.46f, 0.19f};
  float road_shade = 0.88f;  // road ribbon against the same surface off the road (driven-in) [-]
  Rgb kerb_red{0.80f, 0.08f, 0.06f};
  Rgb kerb_white{0.95f, 0.95f, 0.95f};
  Rgb line_white{0.97f, 0.97f, 0.95f};
  Rgb sector_yellow{0.95f, 0.80f, 0.10f};
};

struct CameraPost {
  std::array<double, 3> position_m{};  // camera eye [m]
  double s_m = 0;                      // centre-line station it watches [m]
};

class Scene {
 public:
  explicit Scene(const tracks::Track& track, const SceneSettings& settings = {});

  const Mesh& terrain() const { return terrain_; }
  // Road ribbon, kerbs, edge/centre lines and timing lines: drawn with a depth offset.
  const Mesh& overlay() const { return overlay_; }
  // One cone in its own frame: base disc centre at the origin, axis +z.
  const Mesh& coneModel() const { return cone_; }
  // The track's cones standing where the track puts them (when a snapshot carries none).
  const std::vector<std::array<double, 3>>& standingCones() const { return standing_cones_; }
  const std::vector<CameraPost>& cameraPosts() const { return camera_posts_; }
  // Terrain samples skipped between mesh vertices (1: every sample) [-].
  int terrainStep() const { return terrain_step_; }
  // World bounds of the terrain: min x, min y, max x, max y [m].
  const std::array<double, 4>& bounds_m() const { return bounds_; }
  std::array<double, 2> heightRange_m() const { return {min_z_, max_z_}; }
  Rgb surfaceColour(tracks::Surface s) const;
  const SceneSettings& settings() const { return settings_; }

 private:
  void buildTerrain(const tracks::Track& track);
  void buildRoad(const tracks::Track& track);
  void buildTimingLines(const tracks::Track& track);
  void buildCones(const tracks::Track& track);
  void buildCameraPosts(const tracks::Track& track);

  SceneSettings settings_;
  Mesh terrain_, overlay_, cone_;
  std::vector<std::array<double, 3>> standing_cones_;
  std::vector<CameraPost> camera_posts_;
  int terrain_step_ = 1;
  std::array<double, 4> bounds_{};
  double min_z_ = 0, max_z_ = 0;
};

}  // namespace render

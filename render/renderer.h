#pragma once
// Draws one frame: sky, terrain, road and markings, tyre marks, cones, the car with its wheels,
// brake lights and ESP/ABS markers, from a Scene, a FrameSnapshot and a Camera, into the
// currently bound framebuffer. Needs a current GLES 3 context (render/egl_context.h). The
// frame depends only on its arguments (and the tyre marks the caller accumulated).
#include <memory>

#include "render/camera.h"
#include "render/frame_profile.h"
#include "render/scene.h"
#include "render/snapshot.h"
#include "render/tyre_marks.h"

namespace render {

constexpr Rgb kGuardsRed{0.78f, 0.04f, 0.03f};
constexpr Rgb kGtSilver{0.58f, 0.59f, 0.62f};  // lit by sun + sky it reads as silver
constexpr Rgb kEspMarker{1.0f, 0.55f, 0.0f};   // orange: the ESP brakes this wheel
constexpr Rgb kAbsMarker{0.1f, 0.45f, 1.0f};   // blue: the ABS releases this wheel

struct RendererSettings {
  CarDimensions car;                                  // drawn size
  Rgb paint = kGuardsRed;                             // body colour
  std::array<double, 3> sun_dir{-0.45, -0.35, 0.82};  // towards the sun, world (normalised) [-]
  Rgb sun{0.92f, 0.88f, 0.80f};                       // direct light
  Rgb sky_ambient{0.52f, 0.56f, 0.64f};               // light from above
  Rgb ground_ambient{0.34f, 0.32f, 0.30f};            // light bounced from below
  Rgb zenith{0.25f, 0.45f, 0.78f};                    // sky straight up
  Rgb horizon{0.74f, 0.82f, 0.90f};                   // sky at the horizon, also the haze colour
  double fog_density_1pm = 1.0 / 1800;                // haze extinction [1/m]
  double marker_height_m = 1.6;                       // ESP/ABS marker above the ground [m]
  double marker_size_m = 0.14;                        // marker radius [m]
  double terrain_lod_distance_m = 120;  // terrain coarsens every this far from the eye [m]
  float ghost_alpha = 0.35f;             // opacity of a ghost car (drawGhost) [0, 1]
  Rgb ghost_tint{0.55f, 0.80f, 1.0f};    // a ghost's paint is multiplied by this (bluish)
};

class Renderer {
 public:
  // Uploads the scene and the car model. Needs a current GL context; throws RenderError.
  // `scene` must outlive the renderer. Destroy it with the same context current.
  explicit Renderer(const Scene& scene, const RendererSettings& settings = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Clears and draws the frame into the bound framebuffer's (0, 0, width, height) viewport.
  void draw(const FrameSnapshot& snap, const Camera& camera, int width, int height,
            const TyreMarks* marks = nullptr);

  // Draws a second car (body and wheels) transparently over the frame draw() left in the bound
  // framebuffer, with the same camera: the ghost of a replayed lap. Depth-tested against the
  // frame but writes no depth, so the ghost never hides the scene behind it.
  void drawGhost(const FrameSnapshot& ghost, const Camera& camera, int width, int height);

  const Scene& scene() const { return scene_; }
  const RendererSettings& settings() const { return settings_; }
  // Terrain and road triangles the last draw() sent after culling and LOD (for benchmarks).
  size_t lastTriangles() const { return triangles_; }
  // Benchmarks only: books each part of draw() (clear, car, cones, road, terrain, decals, sky)
  // into `profiler`, with a glFinish after each (see render/frame_profile.h). Null: off.
  void setProfiler(FrameProfiler* profiler) { profiler_ = profiler; }

 private:
  struct Gpu;
  const Scene& scene_;
  RendererSettings settings_;
  std::unique_ptr<Gpu> gpu_;
  size_t triangles_ = 0;
  FrameProfiler* profiler_ = nullptr;
};

}  // namespace render

#include "render/frame_profile.h"

#include <GLES3/gl3.h>

#include <ctime>

namespace render {

namespace {
double clockMs(clockid_t id) {
  timespec t{};
  clock_gettime(id, &t);
  return 1e3 * double(t.tv_sec) + 1e-6 * double(t.tv_nsec);
}
}  // namespace

void FrameProfiler::begin() {
  glFinish();
  wall0_ms_ = clockMs(CLOCK_MONOTONIC);
  cpu0_ms_ = clockMs(CLOCK_PROCESS_CPUTIME_ID);
  pending_calls_ = pending_triangles_ = 0;
}

void FrameProfiler::mark(const char* part) {
  glFinish();
  const double wall = clockMs(CLOCK_MONOTONIC), cpu = clockMs(CLOCK_PROCESS_CPUTIME_ID);
  FramePartCost* p = nullptr;
  for (FramePartCost& c : parts_)
    if (c.name == part) p = &c;
  if (!p) {
    parts_.push_back(FramePartCost{part});
    p = &parts_.back();
  }
  p->wall_ms += wall - wall0_ms_;
  p->cpu_ms += cpu - cpu0_ms_;
  p->draw_calls += pending_calls_;
  p->triangles += pending_triangles_;
  pending_calls_ = pending_triangles_ = 0;
  wall0_ms_ = wall;
  cpu0_ms_ = cpu;
}

}  // namespace render

#pragma once
// Per-part cost of frames, for benchmarks (never for timed tests). Each mark() calls glFinish,
// so llvmpipe rasterises the part before the next one starts and the part's wall and CPU time
// (all threads of the process: llvmpipe shades on worker threads) are its own. That serialises
// the pipeline, so a profiled frame is slower than an unprofiled one; compare parts as shares.
// Needs a current GL context.
#include <cstddef>
#include <string>
#include <vector>

namespace render {

struct FramePartCost {
  std::string name;
  double wall_ms = 0;     // summed over the frames profiled [ms]
  double cpu_ms = 0;      // process CPU time, all threads, summed [ms]
  long long draw_calls = 0;  // glDraw* calls, summed [-]
  long long triangles = 0;   // triangles those calls sent, summed [-]
};

class FrameProfiler {
 public:
  // Waits for GL to finish what came before and starts the clock for the first part.
  void begin();
  // Waits for GL to finish and books the time since the previous mark (or begin) to `part`.
  void mark(const char* part);
  // Counts a draw call of `triangles` into the part being measured.
  void countDraw(long long triangles) {
    ++pending_calls_;
    pending_triangles_ += triangles;
  }
  void endFrame() { ++frames_; }
  long long frames() const { return frames_; }
  // Parts in the order first seen, summed over all frames.
  const std::vector<FramePartCost>& parts() const { return parts_; }
  void reset() { *this = FrameProfiler{}; }

 private:
  std::vector<FramePartCost> parts_;
  double wall0_ms_ = 0, cpu0_ms_ = 0;
  long long pending_calls_ = 0, pending_triangles_ = 0, frames_ = 0;
};

}  // namespace render

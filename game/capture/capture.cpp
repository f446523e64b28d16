#include "game/capture/capture.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <system_error>

#include "game/capture/snapshot.h"
#include "render/image_io.h"
#include "render/tyre_marks.h"
#include "render/video_writer.h"

namespace game {

namespace {

long long frameTick(double t_s, double step_s) { return std::max(1LL, std::llround(t_s / step_s)); }

std::string framePath(const std::string& dir, int k) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%06d.png", k);
  return (std::filesystem::path(dir) / name).string();
}

std::string seconds(double t_s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g s", t_s);
  return buf;
}

}  // namespace

int plannedFrames(const CaptureRunSettings& s) {
  if (s.at_s) return 1;
  if (s.to_s < 0) return -1;
  int n = 0;
  while (s.from_s + double(n) / s.fps < s.to_s) ++n;
  return n;
}

CaptureOutcome captureRun(const RunSettings& rs, TrackLibrary& library,
                          const CaptureRunSettings& cs) {
  if (cs.fps < 1 || cs.fps > 1000) throw std::invalid_argument("--fps must be 1..1000");
  if (!cs.at_s && cs.out_dir.empty() && cs.video_path.empty() && !cs.frame_sink)
    throw std::invalid_argument("capture: give --out DIR, --video FILE.mp4 or both");
  if (cs.at_s && cs.still_path.empty()) throw std::invalid_argument("--at needs --out FILE.png");
  const auto t0 = std::chrono::steady_clock::now();
  if (!cs.out_dir.empty() && !cs.at_s) {
    std::error_code ec;
    std::filesystem::create_directories(cs.out_dir, ec);
    if (ec || !std::filesystem::is_directory(cs.out_dir))
      throw render::RenderError("cannot create the frame folder " + cs.out_dir + ": " +
                                (ec ? ec.message() : "not a folder"));
  }

  CaptureOutcome out;
  SnapshotBuilder builder;
  render::TyreMarks marks;
  render::StripChartHistory chart;
  std::unique_ptr<render::FrameCapture> capture;  // opened on the first tick, with the run's track
  render::VideoWriter video;
  const int planned = plannedFrames(cs);
  const long long history_every = std::max(1LL, std::llround(1 / (cs.history_hz * rs.step_s)));
  int k = 0;  // next frame
  const double first_s = cs.at_s ? *cs.at_s : cs.from_s;
  long long next_tick = frameTick(first_s, rs.step_s);
  bool finished = false;  // the still is written or the sequence reached --to
  auto last_report = t0;
  // render_fps runs from the first frame's tick to the last frame written: the physics between
  // frames counts, the run-up before --from does not.
  std::chrono::steady_clock::time_point first_frame{}, last_frame{};
  double last_time_s = 0;

  auto renderFrame = [&](const Simulation& sim) {
    if (out.frames_written == 0) first_frame = std::chrono::steady_clock::now();
    const render::FrameSnapshot snap = builder.snapshot(sim);
    const render::Image img = capture->render(snap, &marks, &chart);
    if (cs.at_s) {
      render::writePng(cs.still_path, img);
    } else {
      if (!cs.out_dir.empty()) render::writePng(framePath(cs.out_dir, k), img);
      if (!cs.video_path.empty()) {
        if (!video.isOpen()) video.open(cs.video_path, img.width, img.height, cs.fps);
        video.addFrame(img);
      }
      if (cs.frame_sink) cs.frame_sink(img);
    }
    ++out.frames_written;
    last_frame = std::chrono::steady_clock::now();
  };

  RunHooks hooks;
  hooks.after_tick = [&](const Simulation& sim) {
    builder.tick(sim);
    last_time_s = sim.time_s();
    if (finished) return;
    if (!capture) capture = std::make_unique<render::FrameCapture>(sim.track(), cs.render);
    if (sim.tick() % history_every == 0) {
      const render::FrameSnapshot snap = builder.snapshot(sim);
      marks.add(snap);
      chart.push(snap.time_s, snap.yaw_rate_radps, snap.yaw_ref_radps, snap.body_slip_rad);
    }
    if (sim.tick() != next_tick) return;
    renderFrame(sim);
    ++k;
    if (cs.at_s || (planned >= 0 && k >= planned)) {
      finished = true;
      return;
    }
    next_tick = frameTick(cs.from_s + double(k) / cs.fps, rs.step_s);
    if (cs.progress) {
      const auto now = std::chrono::steady_clock::now();
      if (now - last_report > std::chrono::seconds(2)) {
        last_report = now;
        const double wall = std::chrono::duration<double>(now - first_frame).count();
        if (planned > 0)
          std::fprintf(stderr, "capture: %d/%d frames, t = %.1f s, %.1f frames/s\n",
                       out.frames_written, planned, sim.time_s(), out.frames_written / wall);
        else
          std::fprintf(stderr, "capture: %d frames, t = %.1f s, %.1f frames/s\n",
                       out.frames_written, sim.time_s(), out.frames_written / wall);
      }
    }
  };
  out.run = runManoeuvre(rs, library, hooks);

  if (cs.at_s && out.frames_written == 0)
    throw std::invalid_argument("--at " + seconds(*cs.at_s) + " is past the run's end at " +
                                seconds(last_time_s));
  if (out.frames_written == 0)
    throw std::invalid_argument("--from " + seconds(cs.from_s) + " is past the run's end at " +
                                seconds(last_time_s));
  if (video.isOpen()) {
    out.encoder = video.encoderName();
    out.encoder_note = video.note();
    video.close();
    out.video = cs.video_path;
  }
  const double wall = std::chrono::duration<double>(last_frame - first_frame).count();
  out.render_fps = wall > 0 ? out.frames_written / wall : 0;
  return out;
}

}  // namespace game

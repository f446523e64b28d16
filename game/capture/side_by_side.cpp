#include "game/capture/side_by_side.h"

#include <GLES3/gl3.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "game/capture/capture.h"
#include "render/hud.h"
#include "render/image_io.h"
#include "render/video_writer.h"

namespace game {

namespace {

// The label's text is laid out as the HUD lays out its notes on a frame this tall, so it reads
// at the HUD's own size whatever the band's height [px].
constexpr int kLabelLayoutHeight = 720;

void check(const SideBySideSettings& s) {
  auto even = [](int v) { return v % 2 == 0; };
  if (s.view_width < 64 || s.view_height < 64 || !even(s.view_width) || !even(s.view_height))
    throw std::invalid_argument("side-by-side video: each view must be at least 64x64 px and even (H.264)");
  if (s.label_height < 16 || !even(s.label_height))
    throw std::invalid_argument("side-by-side video: the label band must be at least 16 px and even");
  if (s.fps < 1 || s.fps > 1000) throw std::invalid_argument("side-by-side video: fps must be 1..1000");
}

// The band above a view: the label in the HUD's font and panel, drawn once per video (it does not
// change) in a context of its own, read back and cropped to the band.
render::Image labelBand(const std::string& label, const SideBySideSettings& s) {
  render::HeadlessContext ctx({s.view_width, kLabelLayoutHeight, 0});
  render::Hud hud;
  ctx.bindFramebuffer();
  glClearColor(0.04f, 0.05f, 0.06f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  hud.drawNotes({label}, {}, 0, 0, s.view_width, kLabelLayoutHeight);
  const render::Image full = ctx.readPixels();
  render::Image band;
  band.width = s.view_width;
  band.height = s.label_height;
  band.rgba.resize(size_t(band.width) * band.height * 4);
  // Rows are bottom-up: the band is the full image's top label_height rows.
  const size_t row = size_t(band.width) * 4;
  for (int y = 0; y < band.height; ++y)
    std::memcpy(band.rgba.data() + size_t(band.height - 1 - y) * row, full.pixelFromTop(0, y), row);
  return band;
}

// Pastes `src` into `dst` with its top-left corner at (x, y_top) counted from dst's top.
void paste(render::Image& dst, const render::Image& src, int x, int y_top) {
  const size_t row = size_t(src.width) * 4;
  for (int y = 0; y < src.height; ++y) {
    const int dst_row_from_top = y_top + y;
    uint8_t* to = dst.rgba.data() + (size_t(dst.height - 1 - dst_row_from_top) * dst.width + x) * 4;
    std::memcpy(to, src.pixelFromTop(0, y), row);
  }
}

}  // namespace

void probeSideBySide(const SideBySideSettings& settings) {
  check(settings);
  render::HeadlessContext ctx({16, 16, 0});
  render::Hud hud;  // the fonts the labels and the HUD need
}

SideBySideOutcome writeSideBySide(const std::array<SideBySideView, 2>& views, double clip_s,
                                  const std::string& video_path, const std::string& poster_path,
                                  TrackLibrary& library, const SideBySideSettings& s) {
  check(s);
  if (!(clip_s > 0) || !(views[0].from_s >= 0) || !(views[1].from_s >= 0))
    throw std::invalid_argument("side-by-side video: the clip needs a length > 0 and starts >= 0");
  const std::array<render::Image, 2> bands = {labelBand(views[0].label, s), labelBand(views[1].label, s)};

  CaptureRunSettings cs;
  cs.render.frame = {s.view_width, s.view_height, s.msaa};
  cs.render.camera.mode = s.camera;
  cs.render.draw_hud = s.hud;
  cs.fps = s.fps;
  cs.from_s = views[0].from_s;
  cs.to_s = views[0].from_s + clip_s;
  const int planned = plannedFrames(cs);

  render::Image frame;
  frame.width = 2 * s.view_width;
  frame.height = s.label_height + s.view_height;
  frame.rgba.assign(size_t(frame.width) * frame.height * 4, 0);
  paste(frame, bands[0], 0, 0);
  paste(frame, bands[1], s.view_width, 0);

  SideBySideOutcome out;
  out.poster_frame = planned / 2;
  // Run A's frames are kept (at 640x360 RGBA, 0.9 MB each: 110 MB for a 4 s clip at 30 fps) so run
  // B can be composed and encoded frame by frame as it is simulated; the two runs cannot share one
  // simulation loop (each owns its world).
  std::vector<render::Image> first;
  first.reserve(size_t(std::max(planned, 0)));
  cs.frame_sink = [&](const render::Image& img) { first.push_back(img); };
  out.runs[0] = captureRun(views[0].run, library, cs).run;

  render::VideoWriter video;
  video.open(video_path, frame.width, frame.height, s.fps);
  render::Image last_b, poster;
  auto emit = [&](const render::Image& a, const render::Image& b) {
    paste(frame, a, 0, s.label_height);
    paste(frame, b, s.view_width, s.label_height);
    // A dark seam between the views, so two similar skies do not read as one picture.
    for (int y = 0; y < frame.height; ++y)
      for (int x = s.view_width - 1; x <= s.view_width; ++x) {
        uint8_t* p = frame.rgba.data() + (size_t(y) * frame.width + x) * 4;
        p[0] = p[1] = p[2] = 20, p[3] = 255;
      }
    video.addFrame(frame);
    if (out.frames == out.poster_frame) poster = frame;
    ++out.frames;
  };
  cs.frame_sink = [&](const render::Image& img) {
    const size_t k = size_t(out.frames);
    emit(k < first.size() ? first[k] : first.back(), img);
    last_b = img;
  };
  cs.from_s = views[1].from_s;
  cs.to_s = views[1].from_s + clip_s;
  out.runs[1] = captureRun(views[1].run, library, cs).run;
  // The longer of the two sets the clip's length; the shorter holds its last frame.
  while (size_t(out.frames) < first.size()) emit(first[size_t(out.frames)], last_b);
  out.encoder = video.encoderName();
  out.encoder_note = video.note();
  video.close();
  // After the video, so a failed video leaves no poster that points at nothing.
  render::writePng(poster_path, poster.rgba.empty() ? frame : poster);
  return out;
}

}  // namespace game

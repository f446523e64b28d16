#pragma once
// Two runs side by side in one H.264 MP4: each run is captured by captureRun (the same renderer,
// HUD, tick alignment and video writer as `esplab capture`), and frame k of the video is run A's
// frame k beside run B's frame k, each under a label band naming the run and its result. The
// runs are simulated again here; they are deterministic, so with the same RunSettings they are
// the runs a batch recorded (the caller can compare RunResult::state_hash to prove it).
//
// Frame layout (W = 2 view_width, H = label_height + view_height):
//   +-------------------+-------------------+
//   | label A           | label B           |   label_height
//   +-------------------+-------------------+
//   | A's chase view    | B's chase view    |   view_height
//   |   with its HUD    |   with its HUD    |
//   +-------------------+-------------------+
// Each view starts at its own time (from_s: e.g. where each car reaches the same place on the
// track) and both run clip_s from there, so frame k shows view i at from_s[i] + k / fps. A run
// that ends before its clip does holds its last frame.
#include <array>
#include <string>

#include "game/manoeuvres/manoeuvres.h"
#include "game/manoeuvres/track_library.h"
#include "game/sim/run_result.h"
#include "render/camera.h"
#include "render/egl_context.h"

namespace game {

struct SideBySideSettings {
  int view_width = 640;         // each run's view [px], even, >= 64
  int view_height = 360;        // [px], even, >= 64
  int label_height = 40;        // the label band above each view [px], even, >= 16
  int fps = 30;                 // frames per simulated second [1/s], 1..1000
  int msaa = 4;                 // MSAA samples [-]; 0 or 1: none
  render::CameraMode camera = render::CameraMode::Chase;
  bool hud = true;              // each view's HUD (speed, gear, mode, ABS/TCS/ESP lamps, chart)
};

struct SideBySideView {
  RunSettings run;     // the run, exactly as the batch ran it
  std::string label;   // the band's text, e.g. "race-low: completed, 3 cones, 5.41 s"
  double from_s = 0;   // this view's first frame [s of its run], >= 0
};

struct SideBySideOutcome {
  std::array<RunResult, 2> runs;  // the runs as simulated for the video (state hashes included)
  int frames = 0;                 // video frames written
  int poster_frame = 0;           // which frame the poster is (0-based)
  std::string encoder;            // "libx264", …
  std::string encoder_note;       // the encoder's fallback note ("" with libx264)
};

// Writes `video_path` (MP4, complete or absent: render::VideoWriter writes under a temporary name)
// and `poster_path` (PNG of the clip's middle frame, atomic). Frames at k / fps < clip_s.
// Throws std::invalid_argument for bad settings or a clip past a run's end and render::RenderError
// for EGL, fonts and files (each naming what failed).
SideBySideOutcome writeSideBySide(const std::array<SideBySideView, 2>& views, double clip_s,
                                  const std::string& video_path, const std::string& poster_path,
                                  TrackLibrary& library, const SideBySideSettings& settings = {});

// Checks the settings, opens a headless EGL context and loads the HUD fonts, as writeSideBySide
// will, so a batch can refuse --video before it runs anything. Throws std::invalid_argument or
// render::RenderError with the renderer's message ("no EGL display …").
void probeSideBySide(const SideBySideSettings& settings = {});

}  // namespace game

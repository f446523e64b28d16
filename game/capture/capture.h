#pragma once
// `esplab capture`: one run of a manoeuvre, watched through RunHooks (it cannot change the run),
// rendered at a frame rate of simulated time into PNGs and/or an MP4, or one still.
//
// Frame k shows the state after tick n_k = max(1, round((from + k / fps) / step)), for every k
// with from + k / fps < to (half-open, so 1 s at 10 fps is 10 frames, t = 0.0 … 0.9 s), up to
// the run's end. Tyre marks and the strip chart are fed at history_hz by tick index, whatever
// the frame rate, so a still at t shows what frame t of any capture shows.
#include <functional>
#include <optional>
#include <string>

#include "game/manoeuvres/manoeuvre.h"
#include "game/manoeuvres/manoeuvres.h"
#include "game/sim/run_result.h"
#include "render/capture.h"

namespace game {

struct CaptureRunSettings {
  render::CaptureSettings render;  // frame size, MSAA, camera, HUD
  int fps = 30;                    // frames per simulated second [1/s], 1..1000
  double from_s = 0;               // first frame's time [s], >= 0
  double to_s = -1;                // frames before this time [s]; < 0: to the run's end
  std::optional<double> at_s;      // one still at this time instead of a sequence [s]
  std::string out_dir;             // DIR/frame_000000.png …; "" = no PNG sequence
  std::string still_path;          // the still (with at_s)
  std::string video_path;          // H.264 MP4 of the sequence; "" = none
  double history_hz = 100;         // tyre-mark and strip-chart sampling [Hz], independent of fps
  bool progress = false;           // frames done and frame rate on stderr every ~2 s of wall time
  // Each frame of the sequence, in order, instead of (or besides) files: the side-by-side video
  // (game/capture/side_by_side.h) composes two runs' frames from it.
  std::function<void(const render::Image&)> frame_sink;
};

struct CaptureOutcome {
  RunResult run;             // as `esplab run` gives it (the capture does not change it)
  int frames_written = 0;    // PNGs, video frames or the still (counted once per frame)
  std::string video;         // the MP4 written, "" if none
  std::string encoder;       // the video encoder ("libx264", …), "" if none
  std::string encoder_note;  // the encoder's fallback note ("" with libx264)
  double render_fps = 0;     // frames per wall second from the first frame to the last, physics
                             // between frames included (not the run-up before --from) [1/s]
};

// Frames `s` asks for if the run lasts past to_s: 1 for a still, -1 if open-ended (no --to).
int plannedFrames(const CaptureRunSettings& s);

// Runs and captures. Bad input (a series manoeuvre, --at past the run's end, …) throws
// std::invalid_argument; EGL, fonts and file writes throw render::RenderError; frames already
// written stay, a video is complete or absent.
CaptureOutcome captureRun(const RunSettings& rs, TrackLibrary& library,
                          const CaptureRunSettings& settings);

}  // namespace game

#pragma once
// One sitting of `esplab play` without the window: the player's Simulation, set up exactly as
// `esplab run -m race` sets up its run (a flying start at the track's start line), the ESP mode
// list to switch through while driving, restarts, gears, lap events and the best-lap input log,
// and the ghost's Simulation replaying an input log in lockstep. Everything here is a function
// of the ControlFrames by tick, so it is tested without GL.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "esp/mode.h"
#include "game/capture/snapshot.h"
#include "game/manoeuvres/manoeuvres.h"
#include "game/manoeuvres/track_library.h"
#include "game/sim/input_log.h"
#include "game/sim/run_result.h"
#include "game/sim/simulation.h"
#include "input/controls.h"
#include "render/snapshot.h"

namespace game::play {

// The manoeuvre whose set-up a played run uses, so its input log replays with `esplab run`.
inline constexpr const char* kPlayManoeuvre = "race";

struct SessionSettings {
  std::string track = "race";  // track name or file
  std::string mode = "normal"; // ESP mode to start in: a name or a .json file
  std::string car;             // car file; "" = the built-in 997
  double step_s = 0.001;       // physics step [s]
  std::string device = "keyboard";  // the control source's name, for the lap book
};

// A completed lap, as the lap book stores it.
struct LapEvent {
  RunResult run;            // driver "human", the device, the mode(s), laps_s = {lap time}
  int lap = 0;              // lap number in its run (1 = the first timed lap)
  bool cut = false;         // left the road: not a candidate for the best lap
  bool replayable = false;  // the run since its start line ran in one mode: its log replays
  bool new_best = false;    // fastest replayable, uncut lap of this session so far
};

class PlaySession {
 public:
  // Loads car, mode and track (throws esplab::LoadError or std::invalid_argument on bad input)
  // and starts at the start line.
  PlaySession(const SessionSettings& settings, TrackLibrary& library);
  ~PlaySession();

  // One physics tick: the frame's actions (mode switch, restarts, gears) take effect at this
  // tick boundary, then the car steps with the frame's command. Camera, pause and quit are the
  // loop's and are ignored here.
  void tick(const input::ControlFrame& frame);

  // Restart at the start line (a fresh Simulation, the same flying start as `run -m race`).
  void restartAtStart();
  // Restart on the centre line at the last timing line passed, facing along the road.
  void restartAtLastTimingLine();
  // Next mode in the list (wraps), from the next tick on.
  void nextMode();

  const Simulation& sim() const { return *sim_; }
  render::FrameSnapshot snapshot() const;
  // The ghost's car now, if a ghost is driving (its log not yet over).
  std::optional<render::FrameSnapshot> ghostSnapshot() const;

  const std::vector<std::string>& modeNames() const { return mode_names_; }
  const std::string& modeName() const { return mode_names_[mode_index_]; }
  bool autoShift() const { return auto_shift_; }
  const std::string& trackName() const { return settings_.track; }
  const std::shared_ptr<const tracks::Track>& track() const { return track_; }
  const physics::CarSettings& car() const { return car_; }

  // Completed laps since the last call.
  std::vector<LapEvent> takeLaps();
  // The input log of the best replayable lap so far (from the last start-line start to the
  // tick the lap ended), if there is one.
  const std::optional<InputLog>& bestLapLog() const { return best_log_; }
  std::optional<double> bestLap_s() const { return best_lap_s_; }

  // What an input log of a run started now in the current mode says about it (as runOnce).
  InputLogHeader header() const;
  // Replays `log` as a transparent ghost from every start-line start, in lockstep with the
  // player's ticks: from now if the run has not ticked yet, else from the next start-line start. Throws std::invalid_argument if it was recorded on another manoeuvre or
  // track, or its mode cannot be loaded.
  void setGhost(const InputLog& log);
  // The control source's name for the lap book's device column (a wheel's name, "keyboard").
  void setDevice(std::string name) { settings_.device = std::move(name); }
  bool hasGhost() const { return ghost_log_.has_value() || pending_ghost_.has_value(); }

  long long restarts() const { return restarts_; }
  long long modeSwitches() const { return mode_switches_; }

 private:
  void begin(const tracks::StartPose* pose);  // nullptr: the track's start
  void startGhost();

  SessionSettings settings_;
  TrackLibrary& library_;
  RunSettings run_settings_;
  std::shared_ptr<const tracks::Track> track_;
  physics::CarSettings car_;
  std::string car_path_;
  std::vector<std::string> mode_names_;  // as given (a name or a file)
  std::vector<esp::ModeSettings> modes_;
  size_t mode_index_ = 0;
  SimulationSetup base_setup_;  // the race manoeuvre's set-up in the first mode

  std::unique_ptr<Simulation> sim_;
  SnapshotBuilder snapshots_;
  bool from_start_line_ = true;     // this run began at the start line
  bool one_mode_ = true;            // no mode switch since the run began
  std::string run_mode_;            // the mode the run began in
  std::vector<std::string> lap_modes_;  // modes used during the running lap
  size_t laps_seen_ = 0;
  bool auto_shift_ = true;
  int manual_gear_ = 2;
  std::vector<LapEvent> laps_;
  std::optional<InputLog> best_log_;
  std::optional<double> best_lap_s_;
  long long restarts_ = 0, mode_switches_ = 0;

  std::optional<InputLog> ghost_log_;
  esp::ModeSettings ghost_mode_;
  std::unique_ptr<Simulation> ghost_;
  SnapshotBuilder ghost_snapshots_;
  size_t ghost_tick_ = 0;
  std::optional<InputLog> pending_ghost_;  // takes over at the next start
  esp::ModeSettings pending_ghost_mode_;
};

// Where the best lap's log of a track and mode is kept: DIR/best-<track>-<mode>.csv, with the
// track and mode reduced to their file stems.
std::string bestLapLogPath(const std::string& dir, const std::string& track, const std::string& mode);

}  // namespace game::play

#pragma once
// Play with a wheel, pedals or a pad: an evdev device (live through libevdev) or an evemu
// recording played as if it were one, through input::evdev::DeviceInput — the mapping profile,
// gear shifter and hot-plug neutral that `esplab run --events` uses — so a recording made here
// replays there.
#include <functional>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>

#include "game/play/control_source.h"
#include "input/evdev/force_feedback.h"
#include "input/evdev/live_device.h"
#include "input/evdev/mapper.h"

namespace game::play {

// Wraps a device's event stream and writes every event, as it is applied, to an evemu
// recording (`esplab play --record-events FILE.ev`). The time written is the tick the event
// was applied at (t = tick / 1000 s), not the wall-clock time it arrived: the play loop runs
// ticks in bursts per frame, and a replay (`esplab run --events`) releases each event on the
// tick of its time, so the replay sees every event on the tick play did. Ticks restart at 0 on
// a restart; the recording keeps counting, so it replays the session up to its first restart
// as the same run.
class RecordingEventSource : public input::evdev::EventSource {
 public:
  RecordingEventSource(std::unique_ptr<input::evdev::EventSource> inner, std::ostream& out);
  const input::evdev::DeviceInfo& info() const override { return inner_->info(); }
  Status poll(long long tick, std::vector<input::evdev::InputEvent>& out) override;

 private:
  std::unique_ptr<input::evdev::EventSource> inner_;
  input::evdev::EvemuWriter writer_;
  long long offset_ = 0;     // ticks of earlier runs of the session
  long long last_tick_ = -1;  // the last tick polled, to notice a restart
  std::vector<input::evdev::InputEvent> batch_;
};

class DeviceSource : public ControlSource {
 public:
  // `gearbox_gear`: the car's current gear, for the gear shifter's sequential shifts.
  DeviceSource(std::unique_ptr<input::evdev::EventSource> source, input::evdev::MappingProfile profile,
               const input::evdev::DeviceInputSettings& settings, std::function<int()> gearbox_gear);
  input::ControlFrame sample(long long tick, double speed_mps) override;
  std::string name() const override { return name_; }
  const input::evdev::MappingProfile& profile() const { return input_.mapper().profile(); }

  // Force feedback: `feel` turns what the car does into effect levels (forceFeedback, with the
  // profile's gain) and sends them, if the device takes force feedback and the profile turns it
  // on. A live device's effects are opened on the first call and again after it was unplugged
  // and came back (its effects die with the old file descriptor). Returns the levels sent, or
  // nothing when no force feedback is going to the device.
  std::optional<input::evdev::ForceFeedbackLevels> feel(const input::evdev::ForceFeedbackInputs& in);
  // The live device whose effects `feel` opens (set by openDeviceSource; recordings have none).
  void setLiveDevice(const input::evdev::LiveSource* live) { live_ = live; }
  // Sends the levels to `device` instead (not owned; tests record the uploads this way).
  void setForceFeedback(input::evdev::ForceFeedbackDevice* device) { fixed_ffb_ = device; }

 private:
  input::evdev::DeviceInput input_;
  const input::evdev::LiveSource* live_ = nullptr;
  std::unique_ptr<input::evdev::ForceFeedbackDevice> live_ffb_;
  int live_ffb_fd_ = -1;  // the descriptor live_ffb_ was opened on
  input::evdev::ForceFeedbackDevice* fixed_ffb_ = nullptr;
  std::function<int()> gearbox_gear_;
  std::string name_;
};

// A device drives; the keyboard's keys (Esc, P, C, M, R, …) still act, so a wheel without a
// quit button can leave play. Actions of both are reported; the command is the device's.
class DeviceWithKeyboard : public ControlSource {
 public:
  DeviceWithKeyboard(ControlSource& device, ControlSource& keyboard) : device_(device), keyboard_(keyboard) {}
  input::ControlFrame sample(long long tick, double speed_mps) override {
    input::ControlFrame f = device_.sample(tick, speed_mps);
    f.actions |= keyboard_.sample(tick, speed_mps).actions;
    return f;
  }
  std::string name() const override { return device_.name(); }

 private:
  ControlSource& device_;
  ControlSource& keyboard_;
};

struct DeviceChoice {
  std::string device;        // "auto", an evdev node (/dev/input/eventN) or an evemu file (.ev)
  std::string mapping;       // profile file; "" = the preset for the device's vendor:product
  std::ostream* record = nullptr;  // --record-events: the raw events go here (evemu format)
  double max_steer_wheel_rad = 7.34;  // the car's steering-wheel angle at full lock [rad]
};

// The device `choice` names, ready to drive, or nullptr for "auto" when there is no game
// controller (the keyboard drives then; `note` says so). Throws std::invalid_argument when a
// node cannot be opened (for lack of permission: with what to do about it) and
// esplab::LoadError for a bad recording or profile.
std::unique_ptr<DeviceSource> openDeviceSource(const DeviceChoice& choice, std::function<int()> gearbox_gear,
                                               std::string& note);

}  // namespace game::play

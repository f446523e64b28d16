#pragma once
// `esplab devices --calibrate`: a person moves each control in turn and a mapping profile is
// written. The logic is this pure state machine over evdev events (tested with a recording);
// the terminal part in game/cli/cmd_devices.cpp only prints prompts and feeds events.
#include <map>
#include <string>

#include "input/evdev/device_info.h"
#include "input/evdev/mapping.h"

namespace input::evdev {

enum class CalibrationStep { Steering, Throttle, Brake, Clutch, ShiftUp, ShiftDown, Done };

struct CalibrationSettings {
  double full_travel_share = 0.6;  // an axis counts as moved when it travelled this share of its range [-]
  double return_share = 0.15;      // ... and is back within this share of where it started [-]
};

class Calibration {
 public:
  explicit Calibration(DeviceInfo device, const CalibrationSettings& s = {});

  CalibrationStep step() const { return step_; }
  bool done() const { return step_ == CalibrationStep::Done; }
  // What to ask the person for the current step.
  std::string prompt() const;
  // Feeds one event; true when it completed the current step (the next one begins).
  bool handle(const InputEvent& e);
  // The person has no such control (no clutch, no paddles): go on without it.
  void skip();
  // The profile learnt so far (steering as a 900° wheel for a wheel, a stick with a response
  // curve for a pad; pedals with the rest end they were found at).
  MappingProfile profile() const { return profile_; }

 private:
  void begin(CalibrationStep s);
  bool assigned(int axis) const;
  bool handleAxis(const InputEvent& e);
  bool handleKey(const InputEvent& e);

  DeviceInfo device_;
  CalibrationSettings s_;
  CalibrationStep step_ = CalibrationStep::Steering;
  MappingProfile profile_;
  std::map<int, int> current_;                // latest value of each axis
  std::map<int, int> start_, lo_, hi_;        // per axis, during the current step
  std::map<int, bool> travelled_;             // per axis, during the current step
};

}  // namespace input::evdev

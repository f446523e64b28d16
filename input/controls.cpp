#include "input/controls.h"

namespace input {

const std::vector<ActionInfo>& actionList() {
  static const std::vector<ActionInfo> list = {
      {Action::ShiftUp, "shift_up", "shift up one gear (manual gears)"},
      {Action::ShiftDown, "shift_down", "shift down one gear (manual gears)"},
      {Action::ToggleAutoShift, "toggle_auto_shift", "switch between automatic and manual gears"},
      {Action::ModeNext, "mode_next", "switch to the next ESP mode while driving"},
      {Action::CameraNext, "camera_next", "switch camera: chase, onboard, trackside, top"},
      {Action::Pause, "pause", "pause or resume"},
      {Action::RestartStart, "restart", "restart at the start line"},
      {Action::RestartLastTiming, "restart_timing", "restart at the last timing line passed"},
      {Action::Quit, "quit", "leave play"},
  };
  return list;
}

const ActionInfo* findAction(std::string_view name) {
  for (const ActionInfo& info : actionList())
    if (info.name == name) return &info;
  return nullptr;
}

DriverCommand safeNeutral(const DriverCommand& last) {
  DriverCommand c = last;
  c.throttle = 0;
  c.brake = 0.3;  // held, not slammed: a lost pedal should not lock the wheels
  c.steer_wheel_rad = 0;
  c.clutch = 0;
  return c;
}

}  // namespace input

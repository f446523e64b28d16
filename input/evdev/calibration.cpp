#include "input/evdev/calibration.h"

#include <linux/input.h>

#include <algorithm>
#include <cstdlib>

namespace input::evdev {

namespace {
bool isPad(const DeviceInfo& d) {
  for (int k : d.keys)
    if (k >= BTN_GAMEPAD && k < BTN_DIGI) return true;
  return false;
}
}  // namespace

Calibration::Calibration(DeviceInfo device, const CalibrationSettings& s) : device_(std::move(device)), s_(s) {
  profile_.name = device_.name.empty() ? "calibrated device" : device_.name;
  if (device_.vendor || device_.product) profile_.devices.push_back({device_.vendor, device_.product});
  profile_.force_feedback = !isPad(device_) && device_.hasFf(FF_CONSTANT);
  begin(CalibrationStep::Steering);
}

std::string Calibration::prompt() const {
  switch (step_) {
    case CalibrationStep::Steering: return "Turn the wheel (or push the stick) fully left and fully right, then back to the centre";
    case CalibrationStep::Throttle: return "Press the throttle pedal (or trigger) all the way and let it go";
    case CalibrationStep::Brake: return "Press the brake pedal (or trigger) all the way and let it go";
    case CalibrationStep::Clutch: return "Press the clutch pedal all the way and let it go (Enter: no clutch)";
    case CalibrationStep::ShiftUp: return "Press the button for shifting up (Enter: none)";
    case CalibrationStep::ShiftDown: return "Press the button for shifting down (Enter: none)";
    case CalibrationStep::Done: return "Done";
  }
  return "";
}

void Calibration::begin(CalibrationStep s) {
  step_ = s;
  start_ = current_;  // an axis not seen yet starts where it is first seen in this step
  lo_ = current_;
  hi_ = current_;
  travelled_.clear();
}

void Calibration::skip() {
  if (!done()) begin(CalibrationStep(int(step_) + 1));
}

bool Calibration::assigned(int axis) const {
  return axis == profile_.steering.axis || axis == profile_.throttle.axis || axis == profile_.brake.axis ||
         axis == profile_.clutch.axis;
}

bool Calibration::handle(const InputEvent& e) {
  if (done()) return false;
  if (e.type == EV_ABS) return handleAxis(e);
  if (e.type == EV_KEY) return handleKey(e);
  return false;
}

bool Calibration::handleAxis(const InputEvent& e) {
  const int code = e.code;
  current_[code] = e.value;
  if (!start_.count(code)) start_[code] = lo_[code] = hi_[code] = e.value;
  lo_[code] = std::min(lo_[code], e.value);
  hi_[code] = std::max(hi_[code], e.value);
  const AxisInfo* a = device_.axis(code);
  if (!a || assigned(code)) return false;
  const double range = double(a->maximum) - double(a->minimum);
  if (step_ == CalibrationStep::Steering) {
    // Both ends reached, then back near the centre.
    if (double(hi_[code]) - lo_[code] >= s_.full_travel_share * range) travelled_[code] = true;
    const double centre = 0.5 * (double(a->minimum) + a->maximum);
    if (!travelled_[code] || std::abs(e.value - centre) > s_.return_share * range) return false;
    profile_.steering.axis = code;
    if (isPad(device_)) {
      profile_.steering.wheel_range_deg = 0;
      profile_.steering.curve_exponent = 1.5;
      profile_.steering.halving_speed_kmh = 120;
    } else {
      profile_.steering.wheel_range_deg = 900;  // the usual lock to lock; the terminal says to edit it
    }
    begin(CalibrationStep::Throttle);
    return true;
  }
  if (step_ != CalibrationStep::Throttle && step_ != CalibrationStep::Brake && step_ != CalibrationStep::Clutch)
    return false;
  const int start = start_[code];
  if (std::max(std::abs(hi_[code] - start), std::abs(start - lo_[code])) >= s_.full_travel_share * range)
    travelled_[code] = true;
  if (!travelled_[code] || std::abs(e.value - start) > s_.return_share * range) return false;
  PedalBinding p;
  p.axis = code;
  p.rests_at_max = (double(a->maximum) - start) < (start - double(a->minimum));  // released nearer the maximum
  p.deadzone = 0.02;
  (step_ == CalibrationStep::Throttle ? profile_.throttle
   : step_ == CalibrationStep::Brake  ? profile_.brake
                                      : profile_.clutch) = p;
  begin(CalibrationStep(int(step_) + 1));
  return true;
}

bool Calibration::handleKey(const InputEvent& e) {
  if (e.value != 1) return false;
  if (step_ != CalibrationStep::ShiftUp && step_ != CalibrationStep::ShiftDown) return false;
  auto& up = profile_.buttons[size_t(Action::ShiftUp)];
  if (std::find(up.begin(), up.end(), int(e.code)) != up.end()) return false;  // already shift-up
  profile_.buttons[size_t(step_ == CalibrationStep::ShiftUp ? Action::ShiftUp : Action::ShiftDown)] = {int(e.code)};
  begin(CalibrationStep(int(step_) + 1));
  return true;
}

}  // namespace input::evdev

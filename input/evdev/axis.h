#pragma once
// Axis normalisation with the device's own range (EVIOCGABS): pure functions, so a live device
// and a recording of it give the same numbers.
#include "input/evdev/device_info.h"

namespace input::evdev {

// A centred axis (steering, stick) to [-1, 1]: minimum → -1, maximum → +1. Values within the
// device's dead band of the centre read 0: the larger of `flat` (the driver's own dead band) and
// `fuzz` (the noise the kernel filters), so a wheel at rest never reads a small steer. Outside
// the band the rest of the travel is rescaled so full lock still reads ±1.
double centredAxis(int raw, const AxisInfo& a);

// A pedal or trigger to [0, 1]: 0 at its rest end (`rests_at_max`: the G29's pedals read 255
// released, a pad's triggers read 0), 1 at the other end; within max(flat, fuzz) of rest it
// reads 0, so a resting pedal with sensor noise is not a light touch.
double pedalAxis(int raw, const AxisInfo& a, bool rests_at_max);

// A symmetric dead zone on a normalised value (|x| ≤ 1): |x| ≤ deadzone reads 0, the rest is
// rescaled to reach ±1 again. deadzone in [0, 1).
double applyDeadzone(double x, double deadzone);

// A pad stick's response curve: sign(x)·|x|^exponent (exponent ≥ 1 gives fine control near the
// centre and full lock at the end).
double responseCurve(double x, double exponent);

}  // namespace input::evdev

#include "input/driver_command.h"

#include <algorithm>
#include <cmath>

namespace input {

namespace {
double pedal(double v) { return std::isfinite(v) ? std::clamp(v, 0.0, 1.0) : 0.0; }
}  // namespace

DriverCommand sanitize(DriverCommand c, int max_gear) {
  c.throttle = pedal(c.throttle);
  c.brake = pedal(c.brake);
  c.clutch = pedal(c.clutch);
  if (!std::isfinite(c.steer_wheel_rad)) c.steer_wheel_rad = 0;
  c.gear = std::clamp(c.gear, -1, max_gear);
  return c;
}

}  // namespace input

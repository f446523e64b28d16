#include "input/evdev/axis.h"

#include <algorithm>
#include <cmath>

namespace input::evdev {

double centredAxis(int raw, const AxisInfo& a) {
  const double centre = 0.5 * (double(a.minimum) + double(a.maximum));
  const double half = 0.5 * (double(a.maximum) - double(a.minimum));
  if (!(half > 0)) return 0;
  const double band = std::min(double(std::max(a.flat, a.fuzz)), 0.9 * half);
  const double d = double(raw) - centre;
  const double mag = std::abs(d) - band;
  if (mag <= 0) return 0;
  return std::copysign(std::min(mag / (half - band), 1.0), d);
}

double pedalAxis(int raw, const AxisInfo& a, bool rests_at_max) {
  const double range = double(a.maximum) - double(a.minimum);
  if (!(range > 0)) return 0;
  const double travel = rests_at_max ? double(a.maximum) - double(raw) : double(raw) - double(a.minimum);
  const double band = std::min(double(std::max(a.flat, a.fuzz)), 0.9 * range);
  return std::clamp((travel - band) / (range - band), 0.0, 1.0);
}

double applyDeadzone(double x, double deadzone) {
  if (!(std::abs(x) > deadzone)) return 0;  // NaN reads 0 too
  return std::copysign(std::min((std::abs(x) - deadzone) / (1 - deadzone), 1.0), x);
}

double responseCurve(double x, double exponent) { return std::copysign(std::pow(std::abs(x), exponent), x); }

}  // namespace input::evdev

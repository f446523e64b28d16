#include "esp/tcs.h"

#include <algorithm>
#include <cmath>

namespace esp {
namespace {
constexpr double kDriverBrakingPedal = 0.02;  // driver braking: TCS stands back [-]
constexpr double kReleasedBelow = 1e-4;       // reduction this small counts as none [-]
}  // namespace

void Tcs::setSettings(const TcsSettings& settings) {
  settings_ = settings;
  if (!settings_.enabled) reset();
}

void Tcs::reset() {
  engine_integral_ = 0;
  engine_reduction_ = 0;
  engine_active_ = false;
  brake_integral_ = {};
  brake_ = {};
}

bool Tcs::active(int wheel) const {
  if (wheel < 2) return false;
  return engine_active_ || brake_[wheel] > 0;
}

double Tcs::slipError(const VehicleEstimate& est, double slip) const {
  // Allowed spin is the target share of speed, but never less than min_slip_speed (launch).
  const double v = std::max(est.speed_mps, 1.0);
  const double allowed = std::max(settings_.slip_target, settings_.min_slip_speed_mps / v);
  return slip - allowed;
}

void Tcs::update(const SensorFrame& m, const VehicleEstimate& est, double dt) {
  if (!settings_.enabled || m.brake_pedal > kDriverBrakingPedal || m.accel_pedal <= 0 ||
      m.gear <= 0) {
    reset();
    return;
  }
  const double slip_rl = est.wheel_slip[kRearLeft];
  const double slip_rr = est.wheel_slip[kRearRight];

  // Engine: PI on the axle's mean slip. The integral winds down when slip is below target,
  // so torque comes back progressively; it never winds below zero (no "negative" cut).
  const double e = slipError(est, 0.5 * (slip_rl + slip_rr));
  engine_integral_ = std::clamp(engine_integral_ + settings_.engine_ki_per_s * e * dt, 0.0, 1.0);
  const double u = std::clamp(settings_.engine_kp * e + engine_integral_, 0.0, 1.0);
  engine_reduction_ = u;
  engine_active_ = u > kReleasedBelow || engine_integral_ > kReleasedBelow;
  if (!engine_active_) {
    engine_reduction_ = 0;
    engine_integral_ = 0;
  }

  // Brake: a single rear wheel spinning well above the other (split mu).
  const double slips[2] = {slip_rl, slip_rr};
  for (int k = 0; k < 2; ++k) {
    const double own = slips[k], other = slips[1 - k];
    const double eb = slipError(est, own);
    const bool alone = own - other > settings_.split_slip_difference && eb > 0;
    double& integral = brake_integral_[k];
    if (alone) {
      integral =
          std::clamp(integral + settings_.brake_ki_per_s * eb * dt, 0.0, settings_.brake_max);
    } else {
      // Once the wheel grips, release at a tenth of the build-up gain per unit slip (1.5/s
      // at the default 15/s): quick enough to hand torque back, slow enough not to chatter.
      integral = std::max(0.0, integral - settings_.brake_ki_per_s * 0.1 * dt);
    }
    double b = integral + (alone ? settings_.brake_kp * eb : 0.0);
    b = std::clamp(b, 0.0, settings_.brake_max);
    brake_[kRearLeft + k] = b > kReleasedBelow ? b : 0.0;
  }
}

}  // namespace esp

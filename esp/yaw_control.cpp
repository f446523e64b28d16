#include "esp/yaw_control.h"

#include <algorithm>
#include <cmath>

namespace esp {
namespace {

// Error beyond a dead-band, growing from zero at its edge (soft, progressive onset).
double beyond(double error, double deadband) {
  const double excess = std::abs(error) - deadband;
  return excess > 0 ? std::copysign(excess, error) : 0.0;
}

constexpr double kTurnLatAccel = 0.5;  // |a_y| that defines the turn direction [m/s^2]
constexpr double kTurnYawRate = 0.02;  // else |psi| that does [rad/s]

}  // namespace

double yawRateReference(const VehicleParams& vehicle, double speed_mps, double steer_wheel_rad,
                        double mu) {
  const double delta = std::clamp(steer_wheel_rad / vehicle.steering_ratio, -vehicle.max_steer_rad,
                                  vehicle.max_steer_rad);
  const double v = std::max(speed_mps, 0.0);
  const double linear =
      v * delta / (vehicle.wheelbase_m + vehicle.understeer_gradient_rad * v * v / kGravity);
  if (v < 0.1) return linear;
  const double limit = mu * kGravity / v;
  return std::clamp(linear, -limit, limit);
}

void YawControl::setSettings(const EspSettings& settings) {
  settings_ = settings;
  if (!settings_.enabled) reset();
}

void YawControl::reset() {
  moment_ = 0;
  yaw_ref_lagged_ = 0;
  state_ = SteerState::kNeutral;
  brake_ = {};
  engine_scale_ = 1;
}

double YawControl::brakeCommandFor(int wheel, double moment_nm) const {
  const bool front = wheel < 2;
  const double half_track = 0.5 * (front ? vehicle_.track_front_m : vehicle_.track_rear_m);
  const double radius = front ? vehicle_.wheel_radius_front_m : vehicle_.wheel_radius_rear_m;
  const double max_torque =
      front ? vehicle_.max_brake_torque_front_nm : vehicle_.max_brake_torque_rear_nm;
  // Brake force F at the contact patch gives F * t/2 about the CoG and needs F * r at the disc.
  return std::abs(moment_nm) / half_track * radius / max_torque;
}

void YawControl::update(const SensorFrame& m, const VehicleEstimate& est, double dt) {
  const double v = est.speed_mps;
  yaw_ref_ = yawRateReference(vehicle_, v, m.steer_wheel_rad, est.mu);
  yaw_error_ = yaw_ref_ - est.yaw_rate_radps;
  if (!settings_.enabled) {
    reset();
    return;
  }

  const double lag = settings_.understeer_reference_lag_s;
  yaw_ref_lagged_ = lag > 0 ? yaw_ref_lagged_ + (yaw_ref_ - yaw_ref_lagged_) * dt / (lag + dt) : yaw_ref_;
  std::array<double, 4> target{};
  moment_ = 0;
  state_ = SteerState::kNeutral;
  if (v >= settings_.min_speed_mps && m.gear >= 0) {
    double turn;
    if (std::abs(m.lat_accel_mps2) > kTurnLatAccel) {
      turn = std::copysign(1.0, m.lat_accel_mps2);
    } else if (std::abs(yaw_ref_) > kTurnYawRate) {
      turn = std::copysign(1.0, yaw_ref_);
    } else {
      turn = std::copysign(1.0, est.yaw_rate_radps);
    }
    // The car yawing less than the reference into the turn is understeer, which may have its
    // own dead-band.
    const bool under_error = (yaw_error_ > 0) == (turn > 0);
    const bool own = under_error && settings_.understeer_own_deadband;
    const double band = own ? settings_.understeer_deadband_radps : settings_.yaw_deadband_radps;
    const double ratio = own ? settings_.understeer_deadband_ratio : settings_.yaw_deadband_ratio;
    const double deadband = band + ratio * std::abs(yaw_ref_);
    double error = yaw_error_;
    if (under_error && lag > 0)
      error = turn * std::max(0.0, turn * (yaw_ref_lagged_ - est.yaw_rate_radps));
    const double gain = settings_.yaw_gain_nms_per_rad * (under_error ? settings_.understeer_gain_ratio : 1.0);
    const double moment =
        gain * beyond(error, deadband) +
        settings_.beta_gain_nm_per_rad * beyond(est.beta_rad, settings_.beta_limit_rad);
    if (std::abs(moment) >= settings_.min_moment_nm) {
      moment_ = moment;
      const bool oversteer = (moment > 0) != (turn > 0);
      state_ = oversteer ? SteerState::kOversteer : SteerState::kUndersteer;
      const bool left_side = moment > 0;  // braking a left wheel yaws the car left
      const int wheel =
          oversteer ? (left_side ? kFrontLeft : kFrontRight) : (left_side ? kRearLeft : kRearRight);
      if (oversteer || settings_.understeer_control)
        target[wheel] = std::min(brakeCommandFor(wheel, moment), settings_.max_active_brake);
    }
  }
  // Slew-rate limit: pressure builds at brake_rise_per_s and is released twice as fast.
  for (int i = 0; i < 4; ++i) {
    const double up = settings_.brake_rise_per_s * dt;
    brake_[i] = std::clamp(target[i], brake_[i] - 2 * up, brake_[i] + up);
    if (brake_[i] < 1e-6) brake_[i] = 0;
  }
  engine_scale_ =
      moment_ == 0
          ? 1.0
          : std::clamp(1.0 - settings_.engine_cut_per_knm *
                                 (state_ == SteerState::kUndersteer ? settings_.understeer_engine_cut_ratio : 1.0) *
                                 std::abs(moment_) / 1000,
                       0.0, 1.0);
}

}  // namespace esp

#pragma once
// State estimation from ECU signals only (no ground truth): the vehicle speed reference, the
// per-wheel slip and rim acceleration, body slip beta and the road friction.
//
// Speed: while braking the fastest wheel is the best lower bound of the true speed, but under
// ABS all four wheels slip, so the reference then follows the measured longitudinal acceleration
// (with the braking pitch's share, `accel_pitch_ratio`, divided out) and may fall at most
// `speed_slope_margin_mps2` faster than it (about the accelerometer's offset); a wheel that recovers in an ABS cycle pulls it back up. Driving (rear-wheel drive), the
// undriven front wheels are the reference. Beta: the exact kinematic relation beta' = cos(beta)
// (a_y cos(beta) - a_x sin(beta)) / v - psi' (the thesis could not use lateral velocity; this
// integrates it), with a leak towards 0 only in linear driving so sensor offsets cannot make it
// drift. The yaw-rate offset is learnt at standstill. Friction: at the limit the road gives what it
// has, so mu follows |a|/g there; off the limit it never falls below |a|/g and recovers slowly to
// the mode's nominal value.
#include <array>

#include "common/units.h"
#include "esp/mode.h"
#include "esp/signals.h"

namespace esp {

inline constexpr double kGravity = units::kGravity_mps2;  // [m/s^2]

struct VehicleEstimate {
  double speed_mps = 0;                      // longitudinal speed reference v_x [m/s]
  double beta_rad = 0;                       // body slip atan(v_y / v_x) [rad]
  double mu = 1;                             // friction estimate [-]
  double yaw_rate_radps = 0;                 // offset-corrected yaw rate [rad/s]
  double yaw_rate_offset_radps = 0;          // learnt yaw sensor offset [rad/s]
  bool near_limit = false;                   // the tyres are at the friction limit
  std::array<double, 4> wheel_speed_mps{};   // rim speed omega * r [m/s]
  std::array<double, 4> wheel_slip{};        // (rim speed at CoG - v) / max(v, 1): + spin, - lock
  std::array<double, 4> wheel_accel_mps2{};  // rim acceleration, filtered [m/s^2]
};

class Estimator {
 public:
  Estimator(const VehicleParams& vehicle, const EstimatorSettings& settings);
  void setSettings(const EstimatorSettings& settings) { settings_ = settings; }

  // What the controller did at its last tick.
  struct Context {
    bool braking = false;     // a brake is applied (driver or controller)
    bool abs_active = false;  // ABS regulates some wheel: no wheel speed can be trusted
    bool at_limit = false;    // ABS/TCS/ESP regulate (the estimator adds its own yaw check)
  };
  // `dt` is the ECU period [s].
  const VehicleEstimate& update(const SensorFrame& m, double dt, const Context& context);
  const VehicleEstimate& estimate() const { return est_; }

  // Linear bicycle-model yaw rate v * delta / (L + K_us v^2 / g), unlimited [rad/s].
  double linearYawRate(double speed_mps, double steer_wheel_rad) const;

 private:
  void updateSpeed(const SensorFrame& m, double dt, const Context& context);
  void updateFriction(const SensorFrame& m, double dt, bool at_limit);
  void updateBeta(const SensorFrame& m, double dt);

  VehicleParams vehicle_;
  EstimatorSettings settings_;
  VehicleEstimate est_;
  bool initialised_ = false;
  std::array<double, 4> prev_rim_mps_{};
  double stable_time_s_ = 0;  // wheels running at the car's deceleration for this long [s]
  double standstill_time_s_ = 0;
};

}  // namespace esp

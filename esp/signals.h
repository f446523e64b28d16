#pragma once
// The ECU boundary (thesis 2.4.1 and Appendix B, made clean): what a production ESP ECU
// measures, and what it commands. Units SI, signs ISO 8855 (yaw rate and steering positive
// to the left, lateral acceleration positive to the left). Wheel order: FL, FR, RL, RR.
#include <array>
#include <cstdint>
#include <limits>

namespace esp {

enum Wheel : int { kFrontLeft = 0, kFrontRight = 1, kRearLeft = 2, kRearRight = 3 };

struct SensorFrame {
  double time_s = 0;                          // simulation time [s]
  double accel_pedal = 0;                     // driver's accelerator pedal [0, 1]
  double brake_pedal = 0;                     // driver's brake pedal [0, 1]
  double steer_wheel_rad = 0;                 // steering-wheel angle [rad], + left
  double yaw_rate_radps = 0;                  // body yaw rate [rad/s], + left
  double lat_accel_mps2 = 0;                  // body lateral acceleration [m/s^2], + left
  double long_accel_mps2 = 0;                 // body longitudinal acceleration [m/s^2], + forward
  std::array<double, 4> wheel_speed_radps{};  // wheel angular speeds [rad/s], + rolling forward
  double engine_rpm = 0;                      // engine speed [rpm]
  int gear = 0;                               // -1 reverse, 0 neutral, 1..6
};

// Per-wheel brake command sent to the hydraulic unit is
//   clamp(brake_pedal * brake_factor[i] + active_brake[i], 0, 1)
// (the thesis's BrakeFactors scale the driver's brake; active_brake is pressure the ESP/TCS
// builds on its own). accel_pedal is the engine demand after intervention.
struct ActuatorDemand {
  double accel_pedal = 0;                          // [0, 1]
  std::array<double, 4> brake_factor{1, 1, 1, 1};  // [0, 1] scale of the driver's brake
  std::array<double, 4> active_brake{};            // [0, 1] brake built by the controller alone
  // Engine drag torque control (MSR): the engine ECU keeps its torque at or above this, so
  // engine braking does not drag the driven wheels into a slip the brakes can no longer undo;
  // -infinity = no request [N*m].
  double min_engine_torque_nm = -std::numeric_limits<double>::infinity();

  double wheelBrake(int i, double brake_pedal) const {
    const double b = brake_pedal * brake_factor[i] + active_brake[i];
    return b < 0 ? 0 : (b > 1 ? 1 : b);
  }
};

// Vehicle constants the ECU is calibrated with (from the car file, filled by game/).
struct VehicleParams {
  double wheelbase_m = 2.350;
  double cog_to_front_axle_m = 1.457;   // CoG to front axle [m] (62 % rear weight)
  double track_front_m = 1.486;
  double track_rear_m = 1.534;
  double wheel_radius_front_m = 0.324;  // rolling radius [m]
  double wheel_radius_rear_m = 0.330;
  double steering_ratio = 14.5;          // steering-wheel angle / road-wheel angle [-]
  double understeer_gradient_rad = 0.0;  // K_us in psi_nom = v delta / (L + K_us v^2 / g) [rad]
  double mass_kg = 1420;
  double cog_height_m = 0.48;
  double max_steer_rad = 0.506;  // max road-wheel angle [rad] (29 deg)
  // Wheel brake torque at a full brake command (1.0); the ESP converts a yaw-moment demand into
  // a brake command with it, so it must match the car file's brake model [N*m], > 0.
  double max_brake_torque_front_nm = 4000;
  double max_brake_torque_rear_nm = 2500;
  double engine_inertia_kgm2 = 0.20;  // engine and flywheel [kg*m^2] (MSR's inertia compensation)
};

}  // namespace esp

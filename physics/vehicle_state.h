#pragma once
// What the vehicle is doing after a tick, and what it is told before one: plain values, no
// Bullet, so drivers, the ESP wiring and the renderer can read them without the physics world.
// Wheel order FL, FR, RL, RR. Body frame ISO 8855: x forward, y left, z up.
#include <array>
#include <limits>

#include "tracks/track.h"

namespace physics {

struct VehicleControls {
  double steer_wheel_rad = 0;             // steering-wheel angle [rad], + left
  double throttle = 0;                    // accelerator [0, 1] (after any ESP intervention)
  std::array<double, 4> brake{};          // per-wheel brake command [0, 1] (hydraulic unit input)
  double clutch = 0;                      // clutch pedal [0, 1], 1 = open
  // The ESP's drag-torque request (MSR): the engine's torque stays at or above this [N m].
  double min_engine_torque_nm = -std::numeric_limits<double>::infinity();
};

struct WheelState {
  double omega_radps = 0;          // spin speed [rad/s]
  double slip_ratio = 0;           // transient slip ratio κ' [-]
  double slip_angle_rad = 0;       // transient slip angle α' [rad]
  double load_n = 0;               // vertical load Fz [N]
  double fx_n = 0, fy_n = 0;       // tyre forces in the wheel's ground frame [N]
  double aligning_torque_nm = 0;   // tyre's aligning torque Mz about the wheel's vertical axis, + left [N m]
  double brake_pressure = 0;       // hydraulic pressure, fraction of full [0, 1]
  double brake_torque_nm = 0;      // brake torque capacity this step [N m]
  double drive_torque_nm = 0;      // torque from the driveline [N m]
  double suspension_length_m = 0;  // [m]
  double road_wheel_angle_rad = 0; // [rad], + left
  double mu = 0;                   // surface peak μ under the wheel [-]
  tracks::Surface surface = tracks::Surface::DryAsphalt;
  bool in_contact = false;
  bool locked = false;             // held at ω = 0 by the brake while the car moves
  int cell_i = -1, cell_j = -1;    // heightfield cell the ray hit
  double contact_x_m = 0, contact_y_m = 0;
  double vx_mps = 0, vy_mps = 0;   // contact-point velocity in the wheel frame [m/s]
};

struct VehicleState {
  double x_m = 0, y_m = 0, z_m = 0;              // CoG position [m]
  double roll_rad = 0, pitch_rad = 0, yaw_rad = 0;
  double vx_mps = 0, vy_mps = 0, vz_mps = 0;      // CoG velocity, body frame [m/s]
  double vel_world[3] = {0, 0, 0};                // [m/s]
  double speed_mps = 0;                           // |horizontal velocity| [m/s]
  double ax_mps2 = 0, ay_mps2 = 0, az_mps2 = 0;   // accelerometer (specific force), body [m/s^2]
  double yaw_rate_radps = 0, roll_rate_radps = 0, pitch_rate_radps = 0;  // body [rad/s]
  double body_slip_rad = 0;                       // β = atan2(vy, vx) [rad]
  double steer_wheel_rad = 0;                     // [rad]
  double road_wheel_rad = 0;                      // mean front road-wheel angle [rad]
  // What the road does to the rack: the front tyres' torque about their steering axes (aligning
  // torque plus the caster trail's arm on the lateral force), + would turn the wheels left. A
  // wheel's force feedback follows it [N m].
  double steering_axis_torque_nm = 0;
  double engine_rpm = 0;
  double engine_torque_nm = 0;  // at the crank, after the idle controller and any MSR floor [N m]
  int gear = 0;
  double throttle = 0;
  std::array<WheelState, 4> wheels{};
};

}  // namespace physics

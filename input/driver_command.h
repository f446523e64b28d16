#pragma once
// What a driver — a person on a wheel or joystick, or a scripted driver — asks of the car each
// tick. Everything downstream (ESP, vehicle) reads this one type.
#include <string>

namespace input {

struct DriverCommand {
  double steer_wheel_rad = 0;  // steering-wheel angle [rad], + left (ISO 8855)
  double throttle = 0;         // accelerator pedal [0, 1]
  double brake = 0;            // brake pedal [0, 1]
  double clutch = 0;           // clutch pedal [0, 1], 1 = fully pressed (disengaged)
  int gear = 1;                // requested gear: -1 reverse, 0 neutral, 1..6
  bool auto_shift = true;      // let the gearbox's shift policy choose the gear
};

// Clamps pedals into [0, 1] and the gear into [-1, max_gear]; a NaN pedal becomes 0 and a NaN
// steering angle 0, so a faulty device or script cannot poison the simulation.
DriverCommand sanitize(DriverCommand c, int max_gear);

}  // namespace input

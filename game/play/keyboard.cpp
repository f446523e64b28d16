#include "game/play/keyboard.h"

#include <algorithm>
#include <cmath>

namespace game::play {

namespace {

double towards(double x, double target, double max_step) {
  if (x < target) return std::min(target, x + max_step);
  return std::max(target, x - max_step);
}

double ramp(double x, bool held, double rise_per_s, double fall_per_s, double dt) {
  return held ? std::min(1.0, x + rise_per_s * dt) : std::max(0.0, x - fall_per_s * dt);
}

}  // namespace

double keyboardSteerLock_rad(const KeyboardSettings& s, double speed_mps) {
  const double v2 = speed_mps * speed_mps;
  const double neutral = v2 > 0 ? s.steer_ratio * s.wheelbase_m * s.lock_lat_accel_mps2 / v2
                                : s.full_lock_wheel_rad;
  return std::clamp(neutral, s.min_lock_fraction * s.full_lock_wheel_rad, s.full_lock_wheel_rad);
}

SmoothedControls smoothKeys(const KeyboardSettings& s, const SmoothedControls& now,
                            const HeldControls& held, double speed_mps, double dt_s) {
  SmoothedControls out = now;
  const double lock = keyboardSteerLock_rad(s, speed_mps);
  const int dir = (held[Control::SteerLeft] ? 1 : 0) - (held[Control::SteerRight] ? 1 : 0);
  const double target = dir * lock;  // + left (ISO 8855)
  // Turning away from centre goes at the steering rate; back towards (or through) centre at the
  // faster centring rate, as a released wheel springs back.
  const bool outward = dir != 0 && std::abs(target) > std::abs(now.steer_wheel_rad) &&
                       (now.steer_wheel_rad == 0 || (now.steer_wheel_rad > 0) == (dir > 0));
  const double rate = outward ? lock / s.steer_time_s : s.full_lock_wheel_rad / s.centre_time_s;
  out.steer_wheel_rad = towards(now.steer_wheel_rad, target, rate * dt_s);
  out.throttle = ramp(now.throttle, held[Control::Throttle], s.throttle_rise_per_s,
                      s.throttle_fall_per_s, dt_s);
  out.brake = ramp(now.brake, held[Control::Brake], s.brake_rise_per_s, s.brake_fall_per_s, dt_s);
  return out;
}

KeyboardSource::KeyboardSource(const KeyboardSettings& settings, double step_s)
    : settings_(settings), step_s_(step_s) {}

void KeyboardSource::onKey(int glfw_key, bool down) {
  const KeyBinding* k = findKey(glfw_key);
  if (!k) return;
  if (k->role == KeyRole::Control) held_.down[size_t(k->control)] = down;
  if (k->role == KeyRole::Action && down) pending_actions_ |= 1u << unsigned(k->action);
}

input::ControlFrame KeyboardSource::sample(long long, double speed_mps) {
  smooth_ = smoothKeys(settings_, smooth_, held_, speed_mps, step_s_);
  input::ControlFrame f;
  f.command.steer_wheel_rad = smooth_.steer_wheel_rad;
  f.command.throttle = smooth_.throttle;
  f.command.brake = smooth_.brake;
  f.actions = pending_actions_;
  pending_actions_ = 0;
  return f;
}

void KeyboardSource::reset() { smooth_ = {}; }

}  // namespace game::play

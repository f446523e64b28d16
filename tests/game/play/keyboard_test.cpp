// Keyboard smoothing (game/play/keyboard.cpp): rates, centring, speed reduction, pedal ramps.
// Units: steering-wheel angle [rad], pedals [0, 1], speed [m/s], time [s].
#include <gtest/gtest.h>

#include <cmath>

#include "game/play/keyboard.h"

namespace game::play {
namespace {

constexpr double kDt = 0.001;  // the physics tick [s]

SmoothedControls hold(const KeyboardSettings& s, SmoothedControls c, const HeldControls& held,
                      double speed_mps, double seconds) {
  for (int i = 0; i < int(std::lround(seconds / kDt)); ++i) c = smoothKeys(s, c, held, speed_mps, kDt);
  return c;
}

HeldControls keys(std::initializer_list<Control> down) {
  HeldControls h;
  for (Control c : down) h.down[size_t(c)] = true;
  return h;
}

TEST(KeyboardSmoothing, SteeringIsRateLimitedTowardTheLock) {
  const KeyboardSettings s;
  const HeldControls left = keys({Control::SteerLeft});
  // Half the steer time reaches half the lock at standstill: a constant rate.
  const SmoothedControls half = hold(s, {}, left, 0, 0.5 * s.steer_time_s);
  EXPECT_NEAR(half.steer_wheel_rad, 0.5 * s.full_lock_wheel_rad, 0.01);
  const SmoothedControls full = hold(s, {}, left, 0, 2 * s.steer_time_s);
  EXPECT_DOUBLE_EQ(full.steer_wheel_rad, s.full_lock_wheel_rad);  // held at the lock, no overshoot
  // Right is negative (ISO 8855: + left); both keys cancel.
  EXPECT_LT(hold(s, {}, keys({Control::SteerRight}), 0, 0.1).steer_wheel_rad, 0);
  EXPECT_EQ(hold(s, {}, keys({Control::SteerLeft, Control::SteerRight}), 0, 0.1).steer_wheel_rad, 0);
}

TEST(KeyboardSmoothing, SelfCentresWhenReleased) {
  const KeyboardSettings s;
  const SmoothedControls locked = hold(s, {}, keys({Control::SteerLeft}), 0, 1.0);
  const SmoothedControls back = hold(s, locked, {}, 0, 1.01 * s.centre_time_s);
  EXPECT_EQ(back.steer_wheel_rad, 0);  // from full lock to centre within centre_time_s
  const SmoothedControls partway = hold(s, locked, {}, 0, 0.5 * s.centre_time_s);
  EXPECT_NEAR(partway.steer_wheel_rad, 0.5 * s.full_lock_wheel_rad, 0.02);
}

TEST(KeyboardSmoothing, LockShrinksWithSpeed) {
  const KeyboardSettings s;
  EXPECT_DOUBLE_EQ(keyboardSteerLock_rad(s, 0), s.full_lock_wheel_rad);
  EXPECT_DOUBLE_EQ(keyboardSteerLock_rad(s, 2), s.full_lock_wheel_rad);  // parking: full lock
  // At 30 m/s the lock turns the car at lock_lat_accel on a neutral model: δ_road = L a / v².
  const double v = 30;
  const double road = keyboardSteerLock_rad(s, v) / s.steer_ratio;
  EXPECT_NEAR(v * v * road / s.wheelbase_m, s.lock_lat_accel_mps2, 1e-9);
  EXPECT_GT(keyboardSteerLock_rad(s, 20), keyboardSteerLock_rad(s, 40));
  EXPECT_DOUBLE_EQ(keyboardSteerLock_rad(s, 1000), s.min_lock_fraction * s.full_lock_wheel_rad);
  // Held at speed, the wheel stops at the reduced lock.
  const SmoothedControls fast = hold(s, {}, keys({Control::SteerLeft}), 40, 1.0);
  EXPECT_NEAR(fast.steer_wheel_rad, keyboardSteerLock_rad(s, 40), 1e-12);
}

TEST(KeyboardSmoothing, PedalsRampAtTheirRates) {
  const KeyboardSettings s;
  const SmoothedControls t = hold(s, {}, keys({Control::Throttle}), 10, 0.1);
  EXPECT_NEAR(t.throttle, s.throttle_rise_per_s * 0.1, 1e-9);
  EXPECT_EQ(hold(s, {}, keys({Control::Throttle}), 10, 1.0).throttle, 1.0);  // saturates at 1
  const SmoothedControls released = hold(s, {1, 1, 1}, {}, 10, 0.05);
  EXPECT_NEAR(released.throttle, 1 - s.throttle_fall_per_s * 0.05, 1e-9);
  EXPECT_NEAR(released.brake, 1 - s.brake_fall_per_s * 0.05, 1e-9);
  EXPECT_NEAR(hold(s, {}, keys({Control::Brake}), 10, 0.1).brake, s.brake_rise_per_s * 0.1, 1e-9);
  EXPECT_EQ(hold(s, {0, 0.5, 0.5}, {}, 10, 1.0).brake, 0.0);  // never below 0
}

TEST(KeyboardSource, ActionsAreEdgesOnKeyDown) {
  KeyboardSource k({}, kDt);
  const KeyBinding* m = findKeyByName("m");
  ASSERT_NE(m, nullptr);
  k.onKey(m->key, true);
  EXPECT_TRUE(k.sample(0, 0).has(input::Action::ModeNext));
  EXPECT_FALSE(k.sample(1, 0).has(input::Action::ModeNext));  // held: no second edge
  k.onKey(m->key, false);
  EXPECT_EQ(k.sample(2, 0).actions, 0u);
  k.onKey(findKeyByName("up")->key, true);
  EXPECT_GT(k.sample(3, 0).command.throttle, 0);
  EXPECT_EQ(k.name(), "keyboard");
}

}  // namespace
}  // namespace game::play

#include "esp/tcs.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/esp/quarter_car.h"

namespace {

using esp::SensorFrame;
using esp::Tcs;
using esp::TcsSettings;
using esp::VehicleEstimate;

constexpr double kDt = 0.005;  // 200 Hz ECU

VehicleEstimate driving(double speed, double rear_left_slip, double rear_right_slip) {
  VehicleEstimate e;
  e.speed_mps = speed;
  e.wheel_slip = {0, 0, rear_left_slip, rear_right_slip};
  return e;
}

SensorFrame fullThrottle() {
  SensorFrame f;
  f.accel_pedal = 1;
  f.gear = 1;
  return f;
}

TEST(Tcs, CutsTorqueAboveTheSlipTargetAndGivesItBackBelow) {
  TcsSettings s;
  s.slip_target = 0.10;  // thesis table 2.2 optimum
  Tcs tcs(s);
  const SensorFrame f = fullThrottle();
  // 8 % slip at 10 m/s: below target, nothing happens (exactly).
  for (int i = 0; i < 40; ++i) tcs.update(f, driving(10, 0.08, 0.08), kDt);
  EXPECT_FALSE(tcs.engineActive());
  EXPECT_EQ(tcs.engineScale(), 1.0);
  // 25 % slip: torque is cut, more the longer it lasts (integral).
  tcs.update(f, driving(10, 0.25, 0.25), kDt);
  const double first = tcs.engineScale();
  EXPECT_LT(first, 1.0);
  for (int i = 0; i < 40; ++i) tcs.update(f, driving(10, 0.25, 0.25), kDt);
  EXPECT_LT(tcs.engineScale(), first);
  EXPECT_GE(tcs.engineScale(), 0.0);
  EXPECT_TRUE(tcs.active(esp::kRearLeft));
  EXPECT_FALSE(tcs.active(esp::kFrontLeft));
  // Slip back at 2 %: the reduction winds down and ends, the driver gets full torque back.
  double last = tcs.engineScale();
  for (int i = 0; i < 400; ++i) {
    tcs.update(f, driving(10, 0.02, 0.02), kDt);
    EXPECT_GE(tcs.engineScale(), last);  // given back monotonically
    last = tcs.engineScale();
  }
  EXPECT_FALSE(tcs.engineActive());
  EXPECT_EQ(tcs.engineScale(), 1.0);
}

TEST(Tcs, BrakesASingleSpinningWheelOnSplitMu) {
  Tcs tcs(TcsSettings{});
  const SensorFrame f = fullThrottle();
  // Rear left on ice spins at 40 %, rear right grips at 3 %.
  for (int i = 0; i < 40; ++i) tcs.update(f, driving(8, 0.40, 0.03), kDt);
  EXPECT_GT(tcs.activeBrake()[esp::kRearLeft], 0.0);
  EXPECT_LE(tcs.activeBrake()[esp::kRearLeft], TcsSettings{}.brake_max);
  EXPECT_EQ(tcs.activeBrake()[esp::kRearRight], 0.0);
  EXPECT_EQ(tcs.activeBrake()[esp::kFrontLeft], 0.0);
  // Both wheels spin alike (uniform low mu): engine only, the brake is released.
  for (int i = 0; i < 400; ++i) tcs.update(f, driving(8, 0.30, 0.30), kDt);
  EXPECT_EQ(tcs.activeBrake()[esp::kRearLeft], 0.0);
  EXPECT_TRUE(tcs.engineActive());
}

TEST(Tcs, StandsBackWhileTheDriverBrakesOrIsOffThePedal) {
  Tcs tcs(TcsSettings{});
  SensorFrame f = fullThrottle();
  f.brake_pedal = 0.5;
  for (int i = 0; i < 20; ++i) tcs.update(f, driving(10, 0.5, 0.5), kDt);
  EXPECT_FALSE(tcs.engineActive());
  f.brake_pedal = 0;
  f.accel_pedal = 0;
  for (int i = 0; i < 20; ++i) tcs.update(f, driving(10, 0.5, 0.5), kDt);
  EXPECT_FALSE(tcs.engineActive());
  EXPECT_EQ(tcs.activeBrake()[esp::kRearLeft], 0.0);
}

// Closed loop on packed snow (Burckhardt shape scaled to peak 0.4, thesis 2.6.2 surface):
// one driven wheel with 1500 N m available at full pedal (first gear, far more than the
// ~460 N m the tyre can take) launches; TCS holds the slip near the 10 % target.
TEST(Tcs, HoldsTheDrivenWheelNearTheTargetDuringASnowLaunch) {
  TcsSettings s;
  s.slip_target = 0.10;
  Tcs tcs(s);
  esp_test::WheelPlant wheel;
  wheel.road = {0.4 * 1.2801 / 1.17, 23.99, 0.4 * 0.52 / 1.17};
  const double mass = wheel.load_n / esp_test::kG * 2;  // the wheel pushes half the car's mass
  double v = 0.5;
  wheel.omega = v / wheel.radius;
  SensorFrame f = fullThrottle();
  double slip_sum = 0;
  int samples = 0;
  for (int tick = 0; tick < 6000; ++tick) {  // 6 s at 1 kHz
    if (tick % 5 == 0) {
      VehicleEstimate e = driving(v, 0, 0);
      const double slip = (wheel.omega * wheel.radius - v) / std::max(v, 1.0);
      e.wheel_slip[esp::kRearLeft] = e.wheel_slip[esp::kRearRight] = slip;
      tcs.update(f, e, kDt);
      if (tick > 1000) {
        slip_sum += slip;
        ++samples;
      }
    }
    wheel.drive_nm = 1500 * f.accel_pedal * tcs.engineScale();
    for (int k = 0; k < 10; ++k) {
      const double fx = wheel.step(0, v, 1e-4);
      v += fx / mass * 1e-4;
    }
  }
  const double mean_slip = slip_sum / samples;
  EXPECT_NEAR(mean_slip, 0.10, 0.04);
  // Acceleration close to what the road allows: peak 0.4 g on the driven half of the load.
  EXPECT_GT(v, 0.5 + 0.85 * 0.4 * esp_test::kG * 0.5 * 6 * 0.9);
}

}  // namespace

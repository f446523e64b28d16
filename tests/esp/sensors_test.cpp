#include "esp/sensors.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using esp::SensorFrame;
using esp::SensorModel;
using esp::SensorSettings;

SensorFrame frameAt(int tick) {
  SensorFrame f;
  f.time_s = tick * 1e-3;
  f.accel_pedal = 0.37;
  f.brake_pedal = 0.11;
  f.yaw_rate_radps = 0.2;
  f.lat_accel_mps2 = 3;
  f.long_accel_mps2 = -2;
  f.steer_wheel_rad = 0.4;
  f.wheel_speed_radps = {60, 61, 59, 58};
  f.engine_rpm = 4100;
  f.gear = 3;
  return f;
}

TEST(Sensors, IdealPassesTheTruthThrough) {
  SensorModel s(SensorSettings::ideal());
  const SensorFrame f = frameAt(5);
  const SensorFrame m = s.measure(f);
  EXPECT_EQ(m.yaw_rate_radps, f.yaw_rate_radps);
  EXPECT_EQ(m.wheel_speed_radps, f.wheel_speed_radps);
  EXPECT_EQ(m.steer_wheel_rad, f.steer_wheel_rad);
}

TEST(Sensors, SameSeedSameNoiseOtherSeedOtherNoise) {
  SensorSettings a;
  SensorSettings b;
  b.seed = a.seed + 1;
  SensorModel s1(a), s2(a), s3(b);
  bool differs = false;
  for (int k = 0; k < 1000; ++k) {
    const SensorFrame f = frameAt(k);
    const SensorFrame m1 = s1.measure(f), m2 = s2.measure(f), m3 = s3.measure(f);
    ASSERT_EQ(m1.yaw_rate_radps, m2.yaw_rate_radps);
    ASSERT_EQ(m1.wheel_speed_radps, m2.wheel_speed_radps);
    differs = differs || m1.yaw_rate_radps != m3.yaw_rate_radps;
  }
  EXPECT_TRUE(differs);
}

// The noise has the configured offset and spread: 20000 samples give the mean within
// 4 sigma / sqrt(n) and the standard deviation within 3 % (quantum kept far below sigma).
TEST(Sensors, NoiseHasTheConfiguredBiasAndSpread) {
  SensorSettings s = SensorSettings::ideal();
  s.enabled = true;
  s.lat_accel = {0.05, 0.2, 0, 0};
  SensorModel model(s);
  const int n = 20000;
  double sum = 0, sum2 = 0;
  for (int k = 0; k < n; ++k) {
    const double e = model.measure(frameAt(k)).lat_accel_mps2 - 3;
    sum += e;
    sum2 += e * e;
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.05, 4 * 0.2 / std::sqrt(n));
  EXPECT_NEAR(sd, 0.2, 0.2 * 0.03);
}

TEST(Sensors, QuantisesAndDelays) {
  SensorSettings s = SensorSettings::ideal();
  s.enabled = true;
  s.yaw_rate = {0, 0, 0.01, 0.010};  // 0.01 rad/s steps, 10 ms delay
  SensorModel model(s);
  for (int k = 0; k < 50; ++k) {
    SensorFrame f = frameAt(k);
    f.yaw_rate_radps = k < 20 ? 0.0 : 0.123;  // step at 20 ms
    const double m = model.measure(f).yaw_rate_radps;
    if (k < 30) {
      EXPECT_EQ(m, 0.0) << k;  // the step shows 10 ms later
    } else {
      EXPECT_NEAR(m, 0.12, 1e-12) << k;  // quantised to 0.01
    }
  }
}

TEST(Sensors, PedalsEngineAndGearAreNotCorrupted) {
  SensorModel model{SensorSettings{}};
  for (int k = 0; k < 100; ++k) {
    const SensorFrame f = frameAt(k);
    const SensorFrame m = model.measure(f);
    ASSERT_EQ(m.accel_pedal, f.accel_pedal);
    ASSERT_EQ(m.brake_pedal, f.brake_pedal);
    ASSERT_EQ(m.engine_rpm, f.engine_rpm);
    ASSERT_EQ(m.gear, f.gear);
    ASSERT_EQ(m.time_s, f.time_s);
  }
}

}  // namespace

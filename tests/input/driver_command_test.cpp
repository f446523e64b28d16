#include "input/driver_command.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

TEST(DriverCommand, SanitizeClampsPedalsAndGear) {
  input::DriverCommand c;
  c.throttle = 1.7;
  c.brake = -0.2;
  c.clutch = std::numeric_limits<double>::quiet_NaN();
  c.steer_wheel_rad = std::numeric_limits<double>::infinity();
  c.gear = 9;
  const auto s = input::sanitize(c, 6);
  EXPECT_EQ(s.throttle, 1.0);
  EXPECT_EQ(s.brake, 0.0);
  EXPECT_EQ(s.clutch, 0.0);
  EXPECT_EQ(s.steer_wheel_rad, 0.0);
  EXPECT_EQ(s.gear, 6);
}

TEST(DriverCommand, SanitizeKeepsValidValuesBitForBit) {
  input::DriverCommand c;
  c.throttle = 0.123456789;
  c.brake = 0.5;
  c.steer_wheel_rad = -1.25;
  c.gear = -1;
  const auto s = input::sanitize(c, 6);
  EXPECT_EQ(s.throttle, c.throttle);
  EXPECT_EQ(s.steer_wheel_rad, c.steer_wheel_rad);
  EXPECT_EQ(s.gear, -1);
}

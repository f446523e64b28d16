#include "input/controls.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace {

TEST(Controls, ActionListCoversEveryActionOnceWithUniqueNames) {
  std::set<std::string> names;
  std::set<int> actions;
  for (const auto& info : input::actionList()) {
    names.insert(std::string(info.name));
    actions.insert(static_cast<int>(info.action));
    EXPECT_EQ(input::findAction(info.name), &info);
  }
  EXPECT_EQ(actions.size(), static_cast<size_t>(input::Action::Count));
  EXPECT_EQ(names.size(), static_cast<size_t>(input::Action::Count));
  EXPECT_EQ(input::findAction("warp_drive"), nullptr);
}

TEST(Controls, ActionBitsAreIndependent) {
  input::ControlFrame f;
  f.set(input::Action::ShiftUp);
  f.set(input::Action::Quit);
  EXPECT_TRUE(f.has(input::Action::ShiftUp));
  EXPECT_TRUE(f.has(input::Action::Quit));
  EXPECT_FALSE(f.has(input::Action::ShiftDown));
}

TEST(Controls, SafeNeutralCutsThrottleAndHoldsTheBrake) {
  input::DriverCommand last;
  last.throttle = 1;
  last.steer_wheel_rad = 2;
  last.gear = 3;
  const input::DriverCommand n = input::safeNeutral(last);
  EXPECT_EQ(n.throttle, 0);
  EXPECT_GT(n.brake, 0);
  EXPECT_EQ(n.steer_wheel_rad, 0);
  EXPECT_EQ(n.gear, 3);  // the gear stays: a sudden neutral would free-wheel
}

}  // namespace

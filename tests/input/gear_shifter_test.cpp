// Gear selection shared by play and replay.
#include "input/gear_shifter.h"

#include <gtest/gtest.h>

using input::Action;

namespace {
uint32_t bit(Action a) { return 1u << unsigned(a); }
}  // namespace

TEST(GearShifter, AutomaticFollowsTheGearboxUntilAPaddle) {
  input::GearShifter g;
  g.update(0, std::nullopt, 3);
  EXPECT_TRUE(g.autoShift());
  EXPECT_EQ(g.gear(), 3);  // the car is in 3rd
  g.update(bit(Action::ShiftDown), std::nullopt, 3);
  EXPECT_FALSE(g.autoShift());  // a paddle pull takes over
  EXPECT_EQ(g.gear(), 2);
  g.update(0, std::nullopt, 5);  // manual: the gearbox's gear no longer moves it
  EXPECT_EQ(g.gear(), 2);
}

TEST(GearShifter, LimitsAndToggle) {
  input::GearShifterSettings s;
  s.initial_gear = 6;
  s.initial_auto = false;
  input::GearShifter g(s);
  g.update(bit(Action::ShiftUp), std::nullopt, 6);
  EXPECT_EQ(g.gear(), 6);  // no 7th
  for (int i = 0; i < 10; ++i) g.update(bit(Action::ShiftDown), std::nullopt, 0);
  EXPECT_EQ(g.gear(), -1);  // down to reverse, no further
  g.update(bit(Action::ToggleAutoShift), std::nullopt, 1);
  EXPECT_TRUE(g.autoShift());
  input::DriverCommand c;
  g.update(0, std::nullopt, 4);
  g.apply(c);
  EXPECT_EQ(c.gear, 4);
  EXPECT_TRUE(c.auto_shift);
}

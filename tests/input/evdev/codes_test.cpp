// Code names through libevdev's tables.
#include "input/evdev/codes.h"

#include <linux/input.h>

#include <gtest/gtest.h>

namespace ev = input::evdev;

TEST(Codes, NamesBothWays) {
  EXPECT_EQ(ev::codeFromName(EV_ABS, "ABS_RZ"), ABS_RZ);
  EXPECT_EQ(ev::codeFromName(EV_KEY, "BTN_TR"), BTN_TR);
  EXPECT_EQ(ev::codeName(EV_ABS, ABS_X), "ABS_X");
  EXPECT_EQ(ev::codeName(EV_FF, FF_CONSTANT), "FF_CONSTANT");
  EXPECT_EQ(ev::codeFromName(EV_ABS, "ABS_NOPE"), -1);
  EXPECT_EQ(ev::codeFromName(EV_ABS, "BTN_TR"), -1);  // a key name is no axis
}

TEST(Codes, NumbersForCodesWithoutANameRoundTrip) {
  // The G29 shifter's first gate lands on 0x12c, which the kernel headers leave unnamed.
  EXPECT_EQ(ev::codeFromName(EV_KEY, "0x12c"), 0x12c);
  EXPECT_EQ(ev::codeFromName(EV_KEY, ev::codeName(EV_KEY, 0x12c)), 0x12c);
  EXPECT_EQ(ev::codeFromName(EV_ABS, "0x100"), -1);  // beyond ABS_MAX (0x3f)
  EXPECT_EQ(ev::codeFromName(EV_KEY, "12x"), -1);
}

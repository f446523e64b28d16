// The calibration state machine on a recording of a person moving each control.
#include "input/evdev/calibration.h"

#include <linux/input.h>

#include <gtest/gtest.h>

#include "input/evdev/evemu.h"
#include "samples.h"

namespace ev = input::evdev;

TEST(Calibration, LearnsAWheelFromARecording) {
  // Steering left, right, centre; throttle (ABS_Z) pressed and released from 255; brake
  // (ABS_RZ) the same; Enter for no clutch; right paddle, left paddle.
  const std::string events =
      "E: 1.000000 0003 0000 32768\n"
      "E: 1.100000 0003 0000 0\n"
      "E: 1.200000 0003 0000 65535\n"
      "E: 1.300000 0003 0000 32000\n"   // back within 15 % of the centre: steering done
      "E: 2.000000 0003 0002 250\n"
      "E: 2.100000 0003 0002 10\n"
      "E: 2.200000 0003 0002 255\n"     // throttle done
      "E: 3.000000 0003 0005 255\n"
      "E: 3.100000 0003 0005 0\n"
      "E: 3.200000 0003 0005 254\n"     // brake done
      "E: 4.000000 0001 0124 1\n"       // shift up
      "E: 4.100000 0001 0124 0\n"
      "E: 4.200000 0001 0124 1\n"       // the same button again: ignored for shift down
      "E: 4.300000 0001 0125 1\n";      // shift down: done
  const ev::Recording r = ev::parseEvemu(samples::kG29Description + events, "cal.ev");
  ev::Calibration cal(r.device);
  std::vector<ev::CalibrationStep> steps;
  for (const ev::InputEvent& e : r.events) {
    if (cal.handle(e)) steps.push_back(cal.step());
    if (cal.step() == ev::CalibrationStep::Clutch) {
      cal.skip();  // the person presses Enter: no clutch
      steps.push_back(cal.step());
    }
  }
  using S = ev::CalibrationStep;
  EXPECT_EQ(steps, (std::vector<S>{S::Throttle, S::Brake, S::Clutch, S::ShiftUp, S::ShiftDown, S::Done}));
  ASSERT_TRUE(cal.done());
  const ev::MappingProfile p = cal.profile();
  EXPECT_EQ(p.steering.axis, ABS_X);
  EXPECT_DOUBLE_EQ(p.steering.wheel_range_deg, 900);  // not a pad: a 900° wheel
  EXPECT_EQ(p.throttle.axis, ABS_Z);
  EXPECT_TRUE(p.throttle.rests_at_max);  // it started at 250 of 0-255
  EXPECT_EQ(p.brake.axis, ABS_RZ);
  EXPECT_EQ(p.clutch.axis, -1);
  EXPECT_EQ(p.buttons[size_t(input::Action::ShiftUp)], std::vector<int>{BTN_TOP2});
  EXPECT_EQ(p.buttons[size_t(input::Action::ShiftDown)], std::vector<int>{BTN_PINKIE});
  EXPECT_TRUE(p.force_feedback);  // the G29 lists FF_CONSTANT
  EXPECT_TRUE(p.matches(r.device));
  // What it writes is a profile the loader reads.
  const ev::MappingProfile again = ev::parseProfile(ev::profileJson(p), "written.json");
  EXPECT_EQ(again.throttle.axis, ABS_Z);
  EXPECT_EQ(again.devices, p.devices);
}

TEST(Calibration, SmallMovesDoNotCount) {
  const ev::Recording r =
      ev::parseEvemu(samples::kG29Description + "E: 1.000000 0003 0000 30000\nE: 1.100000 0003 0000 36000\n"
                                                "E: 1.200000 0003 0000 32768\n", "cal.ev");
  ev::Calibration cal(r.device);
  for (const ev::InputEvent& e : r.events) EXPECT_FALSE(cal.handle(e));  // 9 % of the range, not 60 %
  EXPECT_EQ(cal.step(), ev::CalibrationStep::Steering);
}

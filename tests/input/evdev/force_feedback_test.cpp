// Force-feedback levels from tyre and vehicle quantities.
#include "input/evdev/force_feedback.h"

#include <cmath>

#include <gtest/gtest.h>

namespace ev = input::evdev;

TEST(ForceFeedback, ConstantForceFollowsTheAligningTorqueWithItsSign) {
  ev::ForceFeedbackSettings s;  // full scale 40 N·m, gain 1
  ev::ForceFeedbackInputs in;
  in.speed_mps = 20;
  // In a left turn the aligning torque is negative (it turns the wheels back right): −20 of
  // 40 N·m pulls the rim right with half the device's force.
  in.aligning_torque_nm = -20;
  EXPECT_NEAR(ev::forceFeedback(in, s).constant, -0.5, 1e-12);
  in.aligning_torque_nm = 10;
  EXPECT_NEAR(ev::forceFeedback(in, s).constant, 0.25, 1e-12);
  in.aligning_torque_nm = -100;  // beyond full scale: clipped
  EXPECT_NEAR(ev::forceFeedback(in, s).constant, -1.0, 1e-12);
  s.gain = 0.5;
  EXPECT_NEAR(ev::forceFeedback(in, s).constant, -0.5, 1e-12);
  EXPECT_DOUBLE_EQ(ev::forceFeedback(in, s).spring, 0.0);  // 20 m/s: no parking spring
}

TEST(ForceFeedback, CentringSpringFadesInAtStandstill) {
  const ev::ForceFeedbackSettings s;  // 0.6 at 0 m/s, gone at 3 m/s
  ev::ForceFeedbackInputs in;
  in.speed_mps = 0;
  EXPECT_NEAR(ev::forceFeedback(in, s).spring, 0.6, 1e-12);
  in.speed_mps = 1.5;
  EXPECT_NEAR(ev::forceFeedback(in, s).spring, 0.3, 1e-12);
  in.speed_mps = 3;
  EXPECT_DOUBLE_EQ(ev::forceFeedback(in, s).spring, 0.0);
}

TEST(ForceFeedback, KerbAndAbsRumble) {
  const ev::ForceFeedbackSettings s;
  ev::ForceFeedbackInputs in;
  in.speed_mps = 30;
  EXPECT_DOUBLE_EQ(ev::forceFeedback(in, s).rumble_strong, 0.0);
  in.kerb_contact = true;
  EXPECT_NEAR(ev::forceFeedback(in, s).rumble_strong, 0.6, 1e-12);
  EXPECT_DOUBLE_EQ(ev::forceFeedback(in, s).rumble_weak, 0.0);
  in.abs_active = true;
  EXPECT_NEAR(ev::forceFeedback(in, s).rumble_weak, 0.35, 1e-12);
}

TEST(ForceFeedback, NonFiniteTorqueGivesNoForce) {
  ev::ForceFeedbackInputs in;
  in.aligning_torque_nm = std::nan("");
  in.speed_mps = 10;
  EXPECT_DOUBLE_EQ(ev::forceFeedback(in, {}).constant, 0.0);
}

TEST(ForceFeedback, RecordingDeviceKeepsUploads) {
  ev::RecordingForceFeedback dev;
  ev::ForceFeedbackInputs in;
  in.aligning_torque_nm = 40;
  in.speed_mps = 10;
  ev::ForceFeedbackDevice& d = dev;
  EXPECT_TRUE(d.upload(ev::forceFeedback(in, {})));
  ASSERT_EQ(dev.uploads.size(), 1u);
  EXPECT_NEAR(dev.uploads[0].constant, 1.0, 1e-12);
}

// Events → ControlFrame through a profile: normalisation, dead zones, inversion, pedal
// combining, buttons to shifts, action edges, device loss and recovery.
#include "input/evdev/mapper.h"

#include <linux/input.h>

#include <cmath>
#include <deque>

#include <gtest/gtest.h>

#include "common/units.h"
#include "samples.h"

namespace ev = input::evdev;
using input::Action;

namespace {

ev::DeviceInfo g29() { return ev::parseEvemu(samples::kG29Description + "E: 0.000000 0000 0000 0\n", "g29.ev").device; }
ev::DeviceInfo pad() { return ev::parseEvemu(samples::kPadDescription + "E: 0.000000 0000 0000 0\n", "pad.ev").device; }
ev::MappingProfile profile(const std::string& json) { return ev::parseProfile(json, "test.json"); }
ev::InputEvent abs(int code, int value) { return {0, EV_ABS, uint16_t(code), value}; }
ev::InputEvent key(int code, int value) { return {0, EV_KEY, uint16_t(code), value}; }

// The car's lock: 14.5 × 29° = 420.5° of steering wheel.
constexpr double kCarLockRad = 14.5 * 29 * units::kPi / 180;

ev::MapperSettings carLock() {
  ev::MapperSettings s;
  s.max_steer_wheel_rad = kCarLockRad;
  return s;
}

// A source the test drives: events to hand out and whether the device is plugged in.
class FakeSource : public ev::EventSource {
 public:
  explicit FakeSource(ev::DeviceInfo d) : info_(std::move(d)) {}
  const ev::DeviceInfo& info() const override { return info_; }
  Status poll(long long, std::vector<ev::InputEvent>& out) override {
    if (!connected) return Status::Disconnected;
    out.insert(out.end(), pending.begin(), pending.end());
    pending.clear();
    return Status::Connected;
  }
  ev::DeviceInfo info_;
  std::vector<ev::InputEvent> pending;
  bool connected = true;
};

}  // namespace

TEST(Mapper, G29AtRestGivesNoPedalAndAStraightWheel) {
  // No event yet: every axis at its rest end, 255 on the pedals → 0.
  ev::Mapper m(profile(samples::kPlainWheelProfile), g29(), carLock());
  input::ControlFrame f = m.take(0);
  EXPECT_DOUBLE_EQ(f.command.throttle, 0.0);
  EXPECT_DOUBLE_EQ(f.command.brake, 0.0);
  EXPECT_DOUBLE_EQ(f.command.steer_wheel_rad, 0.0);
  m.handle(abs(ABS_Z, 255));  // an explicit 255 is rest too
  EXPECT_DOUBLE_EQ(m.take(0).command.throttle, 0.0);
  m.handle(abs(ABS_Z, 0));
  EXPECT_DOUBLE_EQ(m.take(0).command.throttle, 1.0);
  EXPECT_TRUE(m.warnings().empty());
}

TEST(Mapper, WheelMapsOneToOneUpToTheCarsLock) {
  ev::Mapper m(profile(samples::kPlainWheelProfile), g29(), carLock());
  // ABS_X 16384 of 0-65535 is ≈ half way to the left end: −0.5 of 450° → 225° to the LEFT,
  // + in ISO 8855 (the axis minimum is full left lock).
  m.handle(abs(ABS_X, 16384));
  const double expected = (32767.5 - 16384) / 32767.5 * 450 * units::kPi / 180;
  EXPECT_NEAR(m.take(0).command.steer_wheel_rad, expected, 1e-9);
  EXPECT_NEAR(expected * 180 / units::kPi, 225.0, 0.01);
  // Full right on the wheel is 450°, beyond the car's 420.5°: held at the car's lock.
  m.handle(abs(ABS_X, 65535));
  EXPECT_NEAR(m.take(0).command.steer_wheel_rad, -kCarLockRad, 1e-12);
}

TEST(Mapper, InversionFlipsTheSteering) {
  std::string json = samples::kPlainWheelProfile;
  json.replace(json.find("\"wheel_range_deg\": 900"), 22, "\"wheel_range_deg\": 900, \"invert\": true");
  ev::Mapper m(profile(json), g29(), carLock());
  m.handle(abs(ABS_X, 16384));
  EXPECT_LT(m.take(0).command.steer_wheel_rad, -3.9);  // −225° = −3.93 rad: now to the right
}

TEST(Mapper, PedalDeadzoneAtRest) {
  ev::Mapper m(profile(R"({"name": "x", "throttle": {"axis": "ABS_Z", "rest": "max", "deadzone": 0.1}})"), g29());
  m.handle(abs(ABS_Z, 240));  // 15/255 = 0.059 pressed: inside the 10 % dead zone
  EXPECT_DOUBLE_EQ(m.take(0).command.throttle, 0.0);
  m.handle(abs(ABS_Z, 0));  // fully pressed is still 1
  EXPECT_DOUBLE_EQ(m.take(0).command.throttle, 1.0);
  m.handle(abs(ABS_Z, 102));  // 153/255 = 0.6 → (0.6 − 0.1) / 0.9 = 0.5556
  EXPECT_NEAR(m.take(0).command.throttle, 0.5 / 0.9, 1e-9);
}

TEST(Mapper, CombinedPedalsSplitOneAxis) {
  // ABS_Z 0-255 centred at 127.5: towards the minimum is throttle, towards the maximum brake.
  ev::Mapper m(profile(R"({"name": "x", "combined_pedals": {"axis": "ABS_Z", "throttle_at": "min"}})"), g29());
  m.handle(abs(ABS_Z, 0));
  input::ControlFrame f = m.take(0);
  EXPECT_DOUBLE_EQ(f.command.throttle, 1.0);
  EXPECT_DOUBLE_EQ(f.command.brake, 0.0);
  m.handle(abs(ABS_Z, 255));
  f = m.take(0);
  EXPECT_DOUBLE_EQ(f.command.throttle, 0.0);
  EXPECT_DOUBLE_EQ(f.command.brake, 1.0);
  m.handle(abs(ABS_Z, 191));  // (191 − 127.5) / 127.5 = 0.498 brake
  EXPECT_NEAR(m.take(0).command.brake, 63.5 / 127.5, 1e-9);
}

TEST(Mapper, StickSteersAShareOfTheCarsLockLessAtSpeed) {
  const auto p = profile(R"({"name": "pad", "steering": {"axis": "ABS_X", "curve_exponent": 2,
      "halving_speed_kmh": 100, "min_share": 0.2}})");
  ev::Mapper m(p, pad(), carLock());
  m.handle(abs(ABS_X, 0));  // full left
  EXPECT_NEAR(m.take(0).command.steer_wheel_rad, kCarLockRad, 1e-12);  // standing: the whole lock
  EXPECT_NEAR(m.take(100 / 3.6).command.steer_wheel_rad, 0.5 * kCarLockRad, 1e-9);  // 100 km/h: half
  EXPECT_NEAR(m.take(1000 / 3.6).command.steer_wheel_rad, 0.2 * kCarLockRad, 1e-9);  // floor 0.2
  // Half stick outside the pad's flat of 15: x = (127.5 − 64 − 15) / 112.5 = 0.431, squared 0.186.
  m.handle(abs(ABS_X, 64));
  const double x = (127.5 - 64 - 15) / 112.5;
  EXPECT_NEAR(m.take(0).command.steer_wheel_rad, x * x * kCarLockRad, 1e-9);
}

TEST(Mapper, ButtonPressIsOneEdgeNotAHeldAction) {
  ev::Mapper m(profile(samples::kPlainWheelProfile), g29());
  m.handle(key(BTN_TRIGGER, 1));  // mode_next
  EXPECT_TRUE(m.take(0).has(Action::ModeNext));
  EXPECT_FALSE(m.take(0).has(Action::ModeNext));  // still held: no new edge
  m.handle(key(BTN_TRIGGER, 2));  // autorepeat is no press
  EXPECT_FALSE(m.take(0).has(Action::ModeNext));
  m.handle(key(BTN_TRIGGER, 0));
  m.handle(key(BTN_TRIGGER, 1));
  EXPECT_TRUE(m.take(0).has(Action::ModeNext));  // released and pressed again
  // A press and release within one tick still counts.
  m.handle(key(BTN_TOP2, 1));
  m.handle(key(BTN_TOP2, 0));
  const input::ControlFrame f = m.take(0);
  EXPECT_TRUE(f.has(Action::ShiftUp));
  EXPECT_FALSE(f.has(Action::ModeNext));
}

TEST(Mapper, MissingAxisIsDroppedWithAWarning) {
  ev::Mapper m(profile(R"({"name": "x", "steering": {"axis": "ABS_WHEEL"}})"), g29());
  ASSERT_EQ(m.warnings().size(), 1u);
  EXPECT_NE(m.warnings()[0].find("ABS_WHEEL"), std::string::npos);
  EXPECT_DOUBLE_EQ(m.take(0).command.steer_wheel_rad, 0.0);
}

TEST(DeviceInput, PaddlesShiftAndLeaveAutomatic) {
  auto src = std::make_unique<FakeSource>(g29());
  FakeSource* s = src.get();
  ev::DeviceInputSettings set;
  set.gears.initial_gear = 1;
  ev::DeviceInput in(std::move(src), profile(samples::kPlainWheelProfile), set);
  input::ControlFrame f = in.tick(0, 0, 2);
  EXPECT_TRUE(f.command.auto_shift);
  s->pending = {key(BTN_TOP2, 1)};
  f = in.tick(1, 10, 2);  // the gearbox is in 2nd: shift up from there
  EXPECT_FALSE(f.command.auto_shift);
  EXPECT_EQ(f.command.gear, 3);
  s->pending = {key(BTN_TOP2, 0), key(BTN_PINKIE, 1)};
  f = in.tick(2, 10, 3);
  EXPECT_EQ(f.command.gear, 2);
}

TEST(DeviceInput, HPatternGateIsTheGear) {
  auto src = std::make_unique<FakeSource>(g29());
  FakeSource* s = src.get();
  const auto p = profile(R"({"name": "h", "h_pattern": {"gear_1": "0x12c", "gear_2": "0x12d", "gear_r": "BTN_TRIGGER_HAPPY3"}})");
  ev::DeviceInput in(std::move(src), p);
  EXPECT_TRUE(in.tick(0, 0, 1).command.auto_shift);  // starting in neutral changes nothing
  s->pending = {key(0x12d, 1)};
  input::ControlFrame f = in.tick(1, 0, 1);
  EXPECT_EQ(f.command.gear, 2);
  EXPECT_FALSE(f.command.auto_shift);
  s->pending = {key(0x12d, 0)};
  EXPECT_EQ(in.tick(2, 0, 2).command.gear, 0);  // out of the gate: neutral
  s->pending = {key(BTN_TRIGGER_HAPPY3, 1)};
  EXPECT_EQ(in.tick(3, 0, 0).command.gear, -1);
}

TEST(DeviceInput, LostDeviceGivesTheSafeNeutralAndRecovers) {
  auto src = std::make_unique<FakeSource>(g29());
  FakeSource* s = src.get();
  ev::DeviceInput in(std::move(src), profile(samples::kPlainWheelProfile));
  s->pending = {abs(ABS_Z, 0), abs(ABS_X, 0)};  // full throttle, full left
  input::ControlFrame f = in.tick(0, 20, 3);
  EXPECT_DOUBLE_EQ(f.command.throttle, 1.0);
  EXPECT_TRUE(f.device_connected);
  s->connected = false;
  f = in.tick(1, 20, 3);
  // input::safeNeutral: throttle off, brake held at 0.3, wheel straight.
  EXPECT_FALSE(f.device_connected);
  EXPECT_DOUBLE_EQ(f.command.throttle, 0.0);
  EXPECT_DOUBLE_EQ(f.command.brake, 0.3);
  EXPECT_DOUBLE_EQ(f.command.steer_wheel_rad, 0.0);
  EXPECT_FALSE(in.tick(2, 20, 3).device_connected);
  // Back: what was held before the loss does not come back stale; new events apply.
  s->connected = true;
  f = in.tick(3, 20, 3);
  EXPECT_TRUE(f.device_connected);
  EXPECT_DOUBLE_EQ(f.command.throttle, 0.0);
  EXPECT_DOUBLE_EQ(f.command.brake, 0.0);
  s->pending = {abs(ABS_RZ, 0)};
  EXPECT_DOUBLE_EQ(in.tick(4, 20, 3).command.brake, 1.0);
}

TEST(RecordedSource, ReleasesEventsByTick) {
  const std::string events =
      "E: 100.000000 0003 0002 0\n"      // tick 0
      "E: 100.002500 0003 0002 255\n"    // 2.5 ms → tick 2
      "E: 100.003000 0003 0002 128\n";   // tick 3
  ev::RecordedSource src(ev::parseEvemu(samples::kG29Description + events, "r.ev"));
  std::vector<ev::InputEvent> out;
  src.poll(0, out);
  EXPECT_EQ(out.size(), 1u);
  src.poll(1, out);
  EXPECT_EQ(out.size(), 1u);
  src.poll(2, out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[1].value, 255);
  src.poll(3, out);
  EXPECT_EQ(out.size(), 3u);
}

// The evemu-record text format: real recordings' quirks read the same, errors name the line.
#include "input/evdev/evemu.h"

#include <linux/input.h>

#include <cstdio>
#include <sstream>

#include <gtest/gtest.h>

#include "common/load_error.h"
#include "samples.h"

namespace ev = input::evdev;

namespace {
std::string where(const std::string& text) {
  try {
    ev::parseEvemu(text, "bad.ev");
  } catch (const esplab::LoadError& e) {
    EXPECT_EQ(e.file(), "bad.ev");
    return e.where();
  }
  return "no error";
}
}  // namespace

TEST(Evemu, ReadsTheDescriptionOfAG29) {
  const ev::Recording r = ev::parseEvemu(samples::kG29Description + "E: 0.000000 0000 0000 0\n", "g29.ev");
  EXPECT_EQ(r.device.name, "Logitech G29 Driving Force Racing Wheel");
  EXPECT_EQ(r.device.vendor, 0x046d);
  EXPECT_EQ(r.device.product, 0xc24f);
  ASSERT_EQ(r.device.axes.size(), 4u);  // ABS_X, ABS_Y, ABS_Z, ABS_RZ
  EXPECT_EQ(r.device.axis(ABS_X)->maximum, 65535);
  EXPECT_EQ(r.device.axis(ABS_RZ)->maximum, 255);
  // From the fifth key line: byte 36 = 0x31 → codes 36·8 + 0, 4 and 5.
  EXPECT_EQ(r.device.keys, (std::vector<int>{BTN_TRIGGER, BTN_TOP2, BTN_PINKIE}));
  EXPECT_EQ(r.device.ff_effects, (std::vector<int>{FF_CONSTANT}));
}

TEST(Evemu, AbsoluteTimesCommentsPaddingAndNegativeValues) {
  const std::string events =
      "E: 1702735200.100000 0003 0000 -0012\t# EV_ABS / ABS_X -12\n"
      "E: 1702735200.100000 0003 0002 0128   # two events in one frame\n"
      "E: 1702735200.100000 0000 0000 0000\t# ------------ SYN_REPORT (0) ---------- +0ms\n"
      "E: 1702735201.002500 0001 0124 1\n";
  const ev::Recording r = ev::parseEvemu(samples::kG29Description + events, "g29.ev");
  ASSERT_EQ(r.events.size(), 4u);
  EXPECT_EQ(r.events[0].time_us, 0);  // times count from the first event
  EXPECT_EQ(r.events[0].value, -12);
  EXPECT_EQ(r.events[1].value, 128);  // "0128" is decimal 128, not octal
  EXPECT_EQ(r.events[3].time_us, 902'500);  // 1.0025 s − 0.1 s
  EXPECT_EQ(r.events[3].code, BTN_TOP2);
  EXPECT_EQ(r.lengthTicks(), 903);  // floor(902.5 ms) + 1
}

TEST(Evemu, EventTickIsTheFloorOfTheMillisecond) {
  EXPECT_EQ(ev::eventTick(0), 0);
  EXPECT_EQ(ev::eventTick(999), 0);    // 0.999 ms applies from tick 0
  EXPECT_EQ(ev::eventTick(1000), 1);
  EXPECT_EQ(ev::eventTick(2500), 2);
}

TEST(Evemu, MalformedLinesNameTheirLineNumber) {
  // Line 3 in each case.
  EXPECT_EQ(where("N: x\nI: 0003 046d c24f 0111\nE: 0.000000 0003 zz 1\n"), "line 3");
  EXPECT_EQ(where("N: x\nA: 00 0 255 0 0 0\nA: 01 10 10 0 0 0\nE: 0.000000 0 0 0\n"), "line 3");  // min = max
  EXPECT_EQ(where("N: x\nE: 1.000000 0000 0000 0\nE: 0.500000 0000 0000 0\n"), "line 3");  // time goes back
  EXPECT_EQ(where("N: x\n\nQ: what\n"), "line 3");  // unknown prefix
  EXPECT_EQ(where("N: x\nE: 0.0 0000 0000 0\nE: 0.1 0000 0000 0\n"), "line 2");  // not 6-digit usec
  EXPECT_EQ(where("N: x\nE: 0.000000 0003 0fff 0\n"), "line 2");  // code beyond ABS_MAX
}

TEST(Evemu, ARecordingWithoutEventsIsRefused) {
  EXPECT_THROW(ev::parseEvemu(samples::kG29Description, "empty.ev"), esplab::LoadError);
}

TEST(Evemu, WrittenRecordingReadsBackTheSame) {
  ev::Recording r = ev::parseEvemu(samples::kG29Description +
                                       "E: 5.000000 0003 0000 100\nE: 5.000000 0000 0000 0\nE: 5.250001 0001 0125 1\n",
                                   "g29.ev");
  const ev::Recording again = ev::parseEvemu(ev::evemuText(r), "again.ev");
  EXPECT_EQ(again.device.name, r.device.name);
  EXPECT_EQ(again.device.product, r.device.product);
  EXPECT_EQ(again.device.keys, r.device.keys);
  EXPECT_EQ(again.device.ff_effects, r.device.ff_effects);
  ASSERT_EQ(again.device.axes.size(), r.device.axes.size());
  ASSERT_EQ(again.events.size(), 3u);
  EXPECT_EQ(again.events[2].time_us, 250'001);
  EXPECT_EQ(again.events[2].code, BTN_PINKIE);
  EXPECT_EQ(ev::evemuEventLine(again.events[0]).substr(0, 26), "E: 0.000000 0003 0000 100\t");
}

TEST(Evemu, WriterBeginMarksTickZero) {
  // play starts at t0; the first real event comes 5.5 ms later: a replay must apply it at tick 5,
  // not at tick 0, so the writer puts a SYN_REPORT at t0 first.
  const ev::DeviceInfo d = ev::parseEvemu(samples::kG29Description + "E: 0.000000 0000 0000 0\n", "g29.ev").device;
  std::ostringstream out;
  ev::EvemuWriter w(out, d);
  w.begin(1'000'000'000);
  w.write({1'000'005'500, EV_ABS, ABS_Z, 0});
  const ev::Recording r = ev::parseEvemu(out.str(), "written.ev");
  ASSERT_EQ(r.events.size(), 2u);
  EXPECT_EQ(r.events[1].time_us, 5500);
  EXPECT_EQ(ev::eventTick(r.events[1].time_us), 5);
}

TEST(Evemu, DeviceWithManyAxesAndEvemuHeaderComments) {
  // evemu-record's header: '#' lines describing every event type; then 27 axes (ABS_X … ABS_MISC
  // and the hats), one of them with a negative range and a resolution.
  std::string text =
      "# EVEMU 1.3\n# Kernel: 6.1.0\n# DMI: dmi:bvnLENOVO\n# Input device name: \"Big Joystick\"\n"
      "# Input device ID: bus 0x03 vendor 0x44f product 0xb10a version 0x100\n"
      "# Supported events:\n#   Event type 0 (EV_SYN)\n#     Event code 0 (SYN_REPORT)\n"
      "N: Big Joystick\nI: 0003 044f b10a 0100\n";
  for (int code = 0; code <= 0x28; ++code) {
    if (code >= 0x0b && code < 0x10) continue;
    char line[64];
    std::snprintf(line, sizeof line, "A: %02x %s\n", code, code == 0x10 ? "-1 1 0 0 0" : "0 1023 4 16 12");
    text += line;
  }
  text += "E: 0.000000 0010 0000 0000\n";  // wrong: type 0x10 does not exist
  EXPECT_THROW(ev::parseEvemu(text, "big.ev"), esplab::LoadError);
  text.replace(text.rfind("0010 0000"), 9, "0003 0010");  // ABS_HAT0X
  text.replace(text.rfind("0000\n"), 5, "-1\n");
  const ev::Recording r = ev::parseEvemu(text, "big.ev");
  EXPECT_EQ(r.device.axes.size(), 0x29u - 5);  // 0x00-0x0a and 0x10-0x28
  ASSERT_NE(r.device.axis(0x10), nullptr);
  EXPECT_EQ(r.device.axis(0x10)->minimum, -1);
  EXPECT_EQ(r.device.axis(0x28)->resolution, 12);
  EXPECT_EQ(r.events[0].value, -1);
}

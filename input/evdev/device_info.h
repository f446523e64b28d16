#pragma once
// What an evdev device says about itself (EVIOCGID, EVIOCGNAME, EVIOCGABS, EVIOCGBIT), whether
// read from a live device or from an evemu recording's description lines, and the evdev event
// itself. Event code names come from libevdev's tables (codes.h), never from a table of ours.
#include <cstdint>
#include <string>
#include <vector>

namespace input::evdev {

// One absolute axis as the kernel reports it (struct input_absinfo).
struct AxisInfo {
  int code = 0;        // ABS_* code
  int minimum = 0;     // raw units
  int maximum = 0;     // raw units
  int fuzz = 0;        // noise the kernel filters out [raw units]
  int flat = 0;        // dead band around the centre (or rest) [raw units]
  int resolution = 0;  // units per mm or per radian, 0 = unknown
};

struct DeviceInfo {
  std::string path;  // /dev/input/eventN, or the recording's file
  std::string name;
  int bustype = 0, vendor = 0, product = 0, version = 0;
  std::vector<AxisInfo> axes;  // ordered by code
  std::vector<int> keys;       // EV_KEY codes the device has, ascending
  std::vector<int> ff_effects; // EV_FF codes (FF_CONSTANT, FF_SPRING, FF_RUMBLE, FF_GAIN, …)

  const AxisInfo* axis(int code) const;
  bool hasKey(int code) const;
  bool hasFf(int code) const;
  // The same physical device again (hot-plug): same name and ids; the node path may differ.
  bool sameDevice(const DeviceInfo& o) const {
    return name == o.name && bustype == o.bustype && vendor == o.vendor && product == o.product;
  }
};

// One evdev event. Times are in microseconds from the first event of a recording (or the
// kernel's clock for a live device); integer, so the tick an event lands on is exact.
struct InputEvent {
  int64_t time_us = 0;
  uint16_t type = 0;
  uint16_t code = 0;
  int32_t value = 0;
};

// The tick (1 kHz simulation) from which an event at time_us applies: floor(t · 1000 / s).
inline long long eventTick(int64_t time_us) { return time_us >= 0 ? time_us / 1000 : -((-time_us + 999) / 1000); }

}  // namespace input::evdev

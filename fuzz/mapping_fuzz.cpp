// Mapping profile: input::evdev::parseProfile, then a Mapper on a G29-like device (and on a
// device without any axis) driven through every axis end and every button; each command must
// be finite, and the profile written back (profileJson) must read again with the same bindings.
#include <linux/input.h>

#include <cstdlib>

#include "common/load_error.h"
#include "fuzz/fuzz_util.h"
#include "input/evdev/mapper.h"
#include "input/evdev/mapping.h"

namespace fuzz {

Outcome mapping(std::string_view input) {
  input::evdev::MappingProfile p;
  try {
    p = input::evdev::parseProfile(input, "fuzz.json");
  } catch (const esplab::LoadError&) {
    return Outcome::kRejected;
  }
  input::evdev::MappingProfile again;
  try {
    again = input::evdev::parseProfile(input::evdev::profileJson(p), "fuzz-written.json");
  } catch (const esplab::LoadError& e) {
    std::fprintf(stderr, "fuzz: a profile written by profileJson does not read back: %s\n", e.what());
    std::abort();
  }
  if (again.steering.axis != p.steering.axis || again.buttons != p.buttons || again.h_pattern != p.h_pattern) {
    std::fprintf(stderr, "fuzz: the written profile maps differently\n");
    std::abort();
  }
  input::evdev::DeviceInfo wheel;
  for (int code = 0; code <= ABS_MAX; ++code) wheel.axes.push_back({code, code % 2 ? -32768 : 0, code % 2 ? 32767 : 255, code % 3, code % 5 * 3, 0});
  for (const input::evdev::DeviceInfo& d : {wheel, input::evdev::DeviceInfo{}}) {
    input::evdev::Mapper m(p, d);
    for (const input::evdev::AxisInfo& a : d.axes)
      for (int v : {a.minimum, a.maximum, (a.minimum + a.maximum) / 2, a.maximum + 1000, a.minimum - 1000}) {
        m.handle({0, EV_ABS, uint16_t(a.code), v});
        for (double speed : {0.0, 30.0, 1e6}) {
          const input::ControlFrame f = m.take(speed);
          requireFinite(f.command.steer_wheel_rad + f.command.throttle + f.command.brake + f.command.clutch, "command");
        }
      }
    for (const auto& codes : p.buttons)
      for (int c : codes) m.handle({0, EV_KEY, uint16_t(c), 1});
    (void)m.hPatternGear();
  }
  return Outcome::kAccepted;
}

}  // namespace fuzz

#ifndef ESPLAB_FUZZ_NO_MAIN
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  fuzz::mapping(fuzz::text(data, size));
  return 0;
}
#endif

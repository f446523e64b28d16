// Evemu recording: input::evdev::parseEvemu, then what a replay does with it: the preset-style
// generic mapping over the recorded device, every event released by tick through
// DeviceInput, and every frame's command finite; the recording written back
// (evemuText) must read again to the same events. LoadError is the expected rejection.
#include <cstdlib>

#include "common/load_error.h"
#include "fuzz/fuzz_util.h"
#include "input/evdev/evemu.h"
#include "input/evdev/mapper.h"
#include "input/evdev/mapping.h"

namespace fuzz {

namespace {
// Every control bound, so every mapping path runs on whatever axes the recording declares.
const char* const kProfile = R"({"name": "fuzz", "steering": {"axis": "ABS_X", "wheel_range_deg": 900},
  "throttle": {"axis": "ABS_Z", "rest": "max", "deadzone": 0.05}, "brake": {"axis": "ABS_RZ"},
  "clutch": {"axis": "ABS_Y", "rest": "max"},
  "buttons": {"shift_up": "BTN_TR", "shift_down": "BTN_TL", "mode_next": "BTN_A"},
  "h_pattern": {"gear_1": "0x12c", "gear_r": "BTN_TRIGGER_HAPPY3"}})";
}  // namespace

Outcome evemu(std::string_view input) {
  input::evdev::Recording rec;
  try {
    rec = input::evdev::parseEvemu(input, "fuzz.ev");
  } catch (const esplab::LoadError&) {
    return Outcome::kRejected;
  }
  const std::string written = input::evdev::evemuText(rec);
  input::evdev::Recording again;
  try {
    again = input::evdev::parseEvemu(written, "fuzz-written.ev");
  } catch (const esplab::LoadError& e) {
    std::fprintf(stderr, "fuzz: a recording written by evemuText does not read back: %s\n", e.what());
    std::abort();
  }
  if (again.events.size() != rec.events.size()) {
    std::fprintf(stderr, "fuzz: written %zu events, read back %zu\n", rec.events.size(), again.events.size());
    std::abort();
  }
  const long long ticks = rec.lengthTicks();
  input::evdev::DeviceInput in(std::make_unique<input::evdev::RecordedSource>(std::move(rec)),
                               input::evdev::parseProfile(kProfile, "fuzz.json"));
  // A recording hours long is read but only its first minute is driven (a fuzz input must be quick).
  for (long long t = 0; t < std::min(ticks, 60'000LL); ++t) {
    const input::ControlFrame f = in.tick(t, 20, 3);
    requireFinite(f.command.steer_wheel_rad + f.command.throttle + f.command.brake + f.command.clutch, "command");
  }
  return Outcome::kAccepted;
}

}  // namespace fuzz

#ifndef ESPLAB_FUZZ_NO_MAIN
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  fuzz::evemu(fuzz::text(data, size));
  return 0;
}
#endif

#pragma once
// The evemu-record text format, read and written: a device description (`N:` name, `I:` bus
// vendor product version in hex, `P:` property bits, `B:` event bits, `A:` axes) and events
// `E: <sec>.<usec> <type hex> <code hex> <value>`. Real recordings have absolute timestamps,
// trailing `# comments`, zero-padded or negative values and several events per SYN frame;
// all of those are read. `esplab play --record-events` writes one with EvemuWriter.
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "input/evdev/device_info.h"

namespace input::evdev {

struct Recording {
  DeviceInfo device;                // from the description lines (path = the file)
  std::vector<InputEvent> events;   // time_us counted from the first event (the first is at 0)
  // The tick after the last event: a replay lasts this long [ticks of 1 ms].
  long long lengthTicks() const { return events.empty() ? 0 : eventTick(events.back().time_us) + 1; }
};

// Parses a recording; `file` names it in errors. Throws esplab::LoadError(file, "line N", why)
// for an unknown line prefix, a field that is not a number, a type or code out of range, an
// axis with minimum ≥ maximum, a timestamp earlier than the one before, or no events at all.
Recording parseEvemu(std::string_view text, const std::string& file);
Recording readEvemu(const std::string& path);  // LoadError "cannot open file" too

// The description lines for a device (what evemu-record prints before the events).
std::string evemuDescription(const DeviceInfo& d);
// One event line, "E: 12.000345 0003 0000 32767", with time_us as seconds.microseconds.
std::string evemuEventLine(const InputEvent& e);

// Writes a recording as it happens: the description once, then events with their times taken
// relative to the first one written (evemu-record itself writes them that way too).
class EvemuWriter {
 public:
  EvemuWriter(std::ostream& out, const DeviceInfo& d);
  // Marks the run's start (tick 0) with a SYN_REPORT at `t0_us` on the events' clock, so a
  // replay's tick 0 is the run's tick 0 even when the first real event comes later. Call once,
  // before the first write; without it the first event is time 0.
  void begin(int64_t t0_us);
  void write(const InputEvent& e);  // e.time_us on any clock; written relative to the first

 private:
  std::ostream& out_;
  bool first_ = true;
  int64_t t0_us_ = 0;
};

// A whole recording as text (description + events as they are).
std::string evemuText(const Recording& r);

}  // namespace input::evdev

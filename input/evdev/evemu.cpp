#include "input/evdev/evemu.h"

#include <linux/input.h>

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <sstream>

#include "common/json_reader.h"
#include "common/load_error.h"
#include "input/evdev/codes.h"

namespace input::evdev {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> fields(std::string_view s) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    const size_t b = i;
    while (i < s.size() && s[i] != ' ' && s[i] != '\t') ++i;
    if (i > b) out.push_back(s.substr(b, i - b));
  }
  return out;
}

class LineParser {
 public:
  LineParser(const std::string& file, int line) : file_(file), line_(line) {}
  [[noreturn]] void fail(const std::string& why) const {
    throw esplab::LoadError(file_, "line " + std::to_string(line_), why);
  }
  long long integer(std::string_view f, int base, const char* what, long long lo, long long hi) const {
    long long v = 0;
    const char* b = f.data();
    const char* e = b + f.size();
    if (base == 10 && b != e && *b == '+') ++b;
    const auto r = std::from_chars(b, e, v, base);
    if (r.ec != std::errc() || r.ptr != e || b == e)
      fail(std::string(what) + " '" + std::string(f) + "' is not a " + (base == 16 ? "hex" : "decimal") + " number");
    if (v < lo || v > hi)
      fail(std::string(what) + " " + std::string(f) + " out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return v;
  }

 private:
  const std::string& file_;
  int line_;
};

// evemu writes each type's bits as bytes, 8 per `B:` line, continuing on the next line.
void addBits(std::vector<int>& codes, int type, int byte_offset, const std::vector<std::string_view>& f,
             const LineParser& p) {
  const int max = maxCode(type);
  for (size_t i = 1; i < f.size(); ++i) {  // f[0] is the type
    const int byte = int(p.integer(f[i], 16, "bit byte", 0, 255));
    for (int bit = 0; bit < 8; ++bit) {
      if (!((byte >> bit) & 1)) continue;
      const int code = (byte_offset + int(i) - 1) * 8 + bit;
      if (code > max) p.fail("bit " + std::to_string(code) + " beyond the highest " + typeName(type) + " code");
      codes.push_back(code);
    }
  }
}

}  // namespace

Recording parseEvemu(std::string_view text, const std::string& file) {
  Recording r;
  r.device.path = file;
  int line_no = 0;
  int key_bytes = 0, ff_bytes = 0;  // bytes of each type's bit mask read so far
  bool have_time = false;
  int64_t first_us = 0, last_us = 0;
  size_t pos = 0;
  while (pos <= text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    const LineParser p(file, line_no);
    if (const size_t hash = line.find('#'); hash != std::string_view::npos && line.substr(0, 2) != "N:")
      line = line.substr(0, hash);  // a trailing comment (a device name may hold '#')
    line = trim(line);
    if (line.empty()) {
      if (end == text.size()) break;
      continue;
    }
    if (line.size() < 2 || line[1] != ':') p.fail("expected 'X: …' (N, I, P, B, A, L, S or E), got '" + std::string(line.substr(0, 20)) + "'");
    const char kind = line[0];
    const std::string_view rest = trim(line.substr(2));
    const std::vector<std::string_view> f = fields(rest);
    switch (kind) {
      case 'N':
        r.device.name = std::string(rest);
        break;
      case 'I': {
        if (f.size() != 4) p.fail("I: needs bus, vendor, product and version in hex");
        r.device.bustype = int(p.integer(f[0], 16, "bus", 0, 0xffff));
        r.device.vendor = int(p.integer(f[1], 16, "vendor", 0, 0xffff));
        r.device.product = int(p.integer(f[2], 16, "product", 0, 0xffff));
        r.device.version = int(p.integer(f[3], 16, "version", 0, 0xffff));
        break;
      }
      case 'P':
      case 'L':
      case 'S':  // properties, LED and switch states: not needed for mapping, but checked
        for (std::string_view x : f) p.integer(x, 16, "byte", 0, 0xffffffffLL);
        break;
      case 'B': {
        if (f.empty()) p.fail("B: needs an event type");
        const int type = int(p.integer(f[0], 16, "event type", 0, EV_MAX));
        if (type == EV_KEY) {
          addBits(r.device.keys, EV_KEY, key_bytes, f, p);
          key_bytes += int(f.size()) - 1;
        } else if (type == EV_FF) {
          addBits(r.device.ff_effects, EV_FF, ff_bytes, f, p);
          ff_bytes += int(f.size()) - 1;
        } else {
          for (size_t i = 1; i < f.size(); ++i) p.integer(f[i], 16, "bit byte", 0, 255);
        }
        break;
      }
      case 'A': {
        if (f.size() != 5 && f.size() != 6) p.fail("A: needs code (hex), min, max, fuzz, flat and optionally resolution");
        AxisInfo a;
        a.code = int(p.integer(f[0], 16, "axis code", 0, ABS_MAX));
        a.minimum = int(p.integer(f[1], 10, "minimum", INT32_MIN, INT32_MAX));
        a.maximum = int(p.integer(f[2], 10, "maximum", INT32_MIN, INT32_MAX));
        a.fuzz = int(p.integer(f[3], 10, "fuzz", 0, INT32_MAX));
        a.flat = int(p.integer(f[4], 10, "flat", 0, INT32_MAX));
        if (f.size() == 6) a.resolution = int(p.integer(f[5], 10, "resolution", INT32_MIN, INT32_MAX));
        if (a.minimum >= a.maximum) p.fail(codeName(EV_ABS, a.code) + ": minimum must be below maximum");
        if (r.device.axis(a.code)) p.fail(codeName(EV_ABS, a.code) + " described twice");
        r.device.axes.push_back(a);
        break;
      }
      case 'E': {
        if (f.size() != 4) p.fail("E: needs time, type, code and value");
        const std::string_view t = f[0];
        const size_t dot = t.find('.');
        if (dot == std::string_view::npos || dot + 7 != t.size())
          p.fail("time '" + std::string(t) + "' is not <seconds>.<6-digit microseconds>");
        const int64_t sec = p.integer(t.substr(0, dot), 10, "seconds", 0, 1'000'000'000'000LL);
        const int64_t usec = p.integer(t.substr(dot + 1), 10, "microseconds", 0, 999'999);
        const int64_t us = sec * 1'000'000 + usec;
        if (have_time && us < last_us) p.fail("time " + std::string(t) + " is earlier than the event before");
        if (!have_time) first_us = us;
        have_time = true;
        last_us = us;
        InputEvent e;
        e.time_us = us - first_us;
        const int type = int(p.integer(f[1], 16, "event type", 0, EV_MAX));
        const int max = maxCode(type);
        if (max < 0) p.fail("unknown event type " + std::string(f[1]));
        e.type = uint16_t(type);
        e.code = uint16_t(p.integer(f[2], 16, "event code", 0, max));
        e.value = int32_t(p.integer(f[3], 10, "value", INT32_MIN, INT32_MAX));
        r.events.push_back(e);
        break;
      }
      default:
        p.fail(std::string("unknown line type '") + kind + ":'");
    }
    if (end == text.size()) break;
  }
  std::sort(r.device.keys.begin(), r.device.keys.end());
  r.device.keys.erase(std::unique(r.device.keys.begin(), r.device.keys.end()), r.device.keys.end());
  std::sort(r.device.axes.begin(), r.device.axes.end(), [](const AxisInfo& a, const AxisInfo& b) { return a.code < b.code; });
  if (r.events.empty()) throw esplab::LoadError(file, "line " + std::to_string(line_no), "no events (E: lines) in the recording");
  return r;
}

Recording readEvemu(const std::string& path) { return parseEvemu(esplab::readTextFile(path), path); }

namespace {
// evemu's bit lines: 8 bytes per line for the type's whole code range.
void writeBits(std::ostream& o, int type, const std::vector<int>& codes) {
  const int bytes = (maxCode(type) + 8) / 8;
  std::vector<int> mask(size_t(bytes), 0);
  for (int c : codes)
    if (c >= 0 && c / 8 < bytes) mask[size_t(c / 8)] |= 1 << (c % 8);
  char buf[8];
  for (int i = 0; i < bytes; i += 8) {
    std::snprintf(buf, sizeof buf, "%02x", type);
    o << "B: " << buf;
    for (int k = i; k < std::min(i + 8, bytes); ++k) {
      std::snprintf(buf, sizeof buf, "%02x", mask[size_t(k)]);
      o << ' ' << buf;
    }
    o << '\n';
  }
}
}  // namespace

std::string evemuDescription(const DeviceInfo& d) {
  std::ostringstream o;
  char buf[64];
  o << "# EVEMU 1.3\n# written by esplab\n";
  o << "N: " << d.name << '\n';
  std::snprintf(buf, sizeof buf, "I: %04x %04x %04x %04x\n", d.bustype, d.vendor, d.product, d.version);
  o << buf;
  std::vector<int> abs_codes, ev_types = {EV_SYN};
  for (const AxisInfo& a : d.axes) abs_codes.push_back(a.code);
  if (!d.keys.empty()) ev_types.push_back(EV_KEY);
  if (!d.axes.empty()) ev_types.push_back(EV_ABS);
  if (!d.ff_effects.empty()) ev_types.push_back(EV_FF);
  writeBits(o, EV_SYN, ev_types);
  if (!d.keys.empty()) writeBits(o, EV_KEY, d.keys);
  if (!d.axes.empty()) writeBits(o, EV_ABS, abs_codes);
  if (!d.ff_effects.empty()) writeBits(o, EV_FF, d.ff_effects);
  for (const AxisInfo& a : d.axes) {
    std::snprintf(buf, sizeof buf, "A: %02x %d %d %d %d %d\n", a.code, a.minimum, a.maximum, a.fuzz, a.flat, a.resolution);
    o << buf;
  }
  return o.str();
}

std::string evemuEventLine(const InputEvent& e) {
  char buf[96];
  const int64_t t = e.time_us < 0 ? 0 : e.time_us;
  std::snprintf(buf, sizeof buf, "E: %lld.%06lld %04x %04x %d", (long long)(t / 1'000'000), (long long)(t % 1'000'000),
                e.type, e.code, e.value);
  std::string s = buf;
  if (e.type != EV_SYN) s += "\t# " + typeName(e.type) + " / " + codeName(e.type, e.code);
  return s;
}

EvemuWriter::EvemuWriter(std::ostream& out, const DeviceInfo& d) : out_(out) { out_ << evemuDescription(d); }

void EvemuWriter::begin(int64_t t0_us) {
  if (first_) write({t0_us, EV_SYN, SYN_REPORT, 0});
}

void EvemuWriter::write(const InputEvent& e) {
  if (first_) t0_us_ = e.time_us;
  first_ = false;
  InputEvent rel = e;
  rel.time_us = e.time_us - t0_us_;
  out_ << evemuEventLine(rel) << '\n';
}

std::string evemuText(const Recording& r) {
  std::ostringstream o;
  EvemuWriter w(o, r.device);
  for (const InputEvent& e : r.events) w.write(e);
  return o.str();
}

}  // namespace input::evdev

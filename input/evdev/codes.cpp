#include "input/evdev/codes.h"

#include <libevdev/libevdev.h>

#include <charconv>
#include <cstdio>

namespace input::evdev {

namespace {
std::string hex(int v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%x", v);
  return buf;
}
}  // namespace

std::string codeName(int type, int code) {
  const char* n = (type < 0 || code < 0) ? nullptr : libevdev_event_code_get_name(unsigned(type), unsigned(code));
  return n ? n : hex(code);
}

std::string typeName(int type) {
  const char* n = type < 0 ? nullptr : libevdev_event_type_get_name(unsigned(type));
  return n ? n : hex(type);
}

int maxCode(int type) { return type < 0 ? -1 : libevdev_event_type_get_max(unsigned(type)); }

int codeFromName(int type, std::string_view name) {
  const int max = maxCode(type);
  if (max < 0 || name.empty()) return -1;
  int value = -1;
  const char* b = name.data();
  const char* e = b + name.size();
  std::from_chars_result r{};
  if (name.size() > 2 && name[0] == '0' && (name[1] == 'x' || name[1] == 'X'))
    r = std::from_chars(b + 2, e, value, 16);
  else if (name[0] >= '0' && name[0] <= '9')
    r = std::from_chars(b, e, value, 10);
  else {
    const int c = libevdev_event_code_from_name_n(unsigned(type), b, name.size());
    return c;  // -1 when libevdev does not know it
  }
  if (r.ec != std::errc() || r.ptr != e || value < 0 || value > max) return -1;
  return value;
}

}  // namespace input::evdev

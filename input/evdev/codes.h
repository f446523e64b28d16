#pragma once
// Evdev type and code names through libevdev's own tables (libevdev_event_code_get_name,
// libevdev_event_code_from_name), so names track the kernel headers libevdev was built with.
#include <string>
#include <string_view>

namespace input::evdev {

// "ABS_X", "BTN_TR", "FF_CONSTANT"; a code the table has no name for gives its number in hex
// ("0x12c": the G29's H-shifter buttons land on such codes).
std::string codeName(int type, int code);
std::string typeName(int type);  // "EV_ABS"; unknown: hex

// A code from its name for a known type: "ABS_X" for EV_ABS, "BTN_TR" or "KEY_A" for EV_KEY;
// also a number written "0x12c" or "300". -1 when unknown or out of the type's range.
int codeFromName(int type, std::string_view name);

// The highest code of a type (libevdev_event_type_get_max); -1 for an unknown type.
int maxCode(int type);

}  // namespace input::evdev

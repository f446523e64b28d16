#include "input/evdev/device_info.h"

#include <algorithm>

namespace input::evdev {

const AxisInfo* DeviceInfo::axis(int code) const {
  for (const AxisInfo& a : axes)
    if (a.code == code) return &a;
  return nullptr;
}

bool DeviceInfo::hasKey(int code) const { return std::binary_search(keys.begin(), keys.end(), code); }
bool DeviceInfo::hasFf(int code) const { return std::find(ff_effects.begin(), ff_effects.end(), code) != ff_effects.end(); }

}  // namespace input::evdev

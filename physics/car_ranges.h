#pragma once
// The car file's documented ranges, read from its loader (physics/car_settings.cpp) so a tool
// that sweeps or tunes car parameters cannot keep a copy that drifts apart.
#include "common/number_range.h"

namespace physics {

// Every scalar number a car file may set, with the range the loader enforces.
esplab::NumberRangeLog carNumberRanges();

}  // namespace physics

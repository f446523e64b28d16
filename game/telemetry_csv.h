#pragma once
#include <string>
#include <vector>

#include "game/run_result.h"

namespace game {
// Telemetry as CSV text: a header of telemetryColumns() (units in the names), one row per sample.
std::string telemetryCsv(const std::vector<TelemetrySample>& samples);
}  // namespace game

#pragma once
// The metrics a tune term or constraint may name: the run's common measurements (toJson's
// top-level numbers and its "metrics" object, plus |β| and |a_y| peaks), then each manoeuvre's
// own results as the registry lists them (ManoeuvreInfo::result_metrics).
#include <optional>
#include <string>
#include <vector>

#include "game/sim/run_result.h"
#include "game/tune/spec.h"

namespace game::tune {

// Metrics every run gives ("time_s", "spun", "body_slip_abs_max_deg", …).
const std::vector<std::string>& commonMetricNames();

// The registry as the spec parser sees it.
const SpecCatalogue& registryCatalogue();

// The metric's value in a run (true/false as 1/0); nullopt when the run did not measure it
// (a race that finished no lap has no lap_time_s).
std::optional<double> metricValue(const RunResult& run, const std::string& metric);

}  // namespace game::tune

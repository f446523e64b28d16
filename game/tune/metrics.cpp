#include "game/tune/metrics.h"

#include <algorithm>
#include <cmath>

#include "game/manoeuvres/manoeuvre.h"

namespace game::tune {
namespace {

// Peaks of either sign, which a constraint such as "β <= 25°" means.
struct AbsPeak {
  const char* name;
  double RunMetrics::*max;
  double RunMetrics::*min;
};
const AbsPeak kAbsPeaks[] = {
    {"body_slip_abs_max_deg", &RunMetrics::body_slip_max_deg, &RunMetrics::body_slip_min_deg},
    {"lat_accel_abs_max_mps2", &RunMetrics::lat_accel_max_mps2, &RunMetrics::lat_accel_min_mps2},
    {"yaw_rate_abs_max_radps", &RunMetrics::yaw_rate_max_radps, &RunMetrics::yaw_rate_min_radps},
};

std::optional<double> number(const nlohmann::json& v) {
  if (v.is_boolean()) return v.get<bool>() ? 1.0 : 0.0;
  if (v.is_number()) return v.get<double>();
  return std::nullopt;
}

}  // namespace

const std::vector<std::string>& commonMetricNames() {
  static const std::vector<std::string> names = [] {
    // toJson is the contract of a run's output: its numbers are the metrics, named as there.
    const nlohmann::json j = toJson(RunResult{});
    std::vector<std::string> n;
    for (auto it = j.begin(); it != j.end(); ++it)
      // aggressiveness is a setting of the run echoed back, not a measurement.
      if ((it.value().is_number() || it.value().is_boolean()) && it.key() != "aggressiveness") n.push_back(it.key());
    for (auto it = j["metrics"].begin(); it != j["metrics"].end(); ++it) n.push_back(it.key());
    for (const AbsPeak& p : kAbsPeaks) n.push_back(p.name);
    return n;
  }();
  return names;
}

const SpecCatalogue& registryCatalogue() {
  static const SpecCatalogue catalogue = [] {
    SpecCatalogue c;
    for (const ManoeuvreInfo& info : manoeuvreList()) {
      SpecCatalogue::Manoeuvre m;
      m.name = info.name;
      m.metrics = commonMetricNames();
      m.metrics.insert(m.metrics.end(), info.result_metrics.begin(), info.result_metrics.end());
      m.gears = info.accepts(kOptionGear);
      m.laps = info.accepts(kOptionLaps);
      m.find_max_speed = info.accepts(kOptionFindMaxSpeed);
      if (m.find_max_speed) m.limit_search_metrics = {kMaxPassSpeedMetric};
      c.manoeuvres.push_back(std::move(m));
    }
    return c;
  }();
  return catalogue;
}

std::optional<double> metricValue(const RunResult& run, const std::string& metric) {
  for (const AbsPeak& p : kAbsPeaks)
    if (metric == p.name) return std::max(std::abs(run.metrics.*p.max), std::abs(run.metrics.*p.min));
  const nlohmann::json j = toJson(run);
  if (j.contains(metric)) return number(j[metric]);
  if (j["metrics"].contains(metric)) return number(j["metrics"][metric]);
  return std::nullopt;
}

}  // namespace game::tune

#include "game/tune/evaluate.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "common/load_error.h"
#include "game/tune/metrics.h"

namespace game::tune {
namespace {

std::string runLabel(const RunSettings& rs) {
  char buf[160];
  std::string s = rs.manoeuvre;
  if (!rs.track.empty()) s += " on " + rs.track;
  if (rs.mu > 0) {
    std::snprintf(buf, sizeof buf, " mu %g", rs.mu);
    s += buf;
  }
  if (rs.gear != -2) s += rs.gear == 0 ? " gear N" : " gear " + std::to_string(rs.gear);
  std::snprintf(buf, sizeof buf, " aggr %.2f", rs.aggressiveness);
  s += buf;
  if (rs.speed_kmh > 0) {
    std::snprintf(buf, sizeof buf, " %g km/h", rs.speed_kmh);
    s += buf;
  }
  if (rs.laps != 1) s += " " + std::to_string(rs.laps) + " laps";
  if (rs.find_max_speed) s += " limit search";
  return s;
}

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

Evaluator::Evaluator(const TuneSpec& spec, EvaluatorSettings settings, TrackLibrary& library)
    : spec_(spec), settings_(settings), library_(library) {
  for (const ObjectiveTerm& t : spec_.objective) term_runs_.push_back(addRuns(t.runs, t.metric, runs_));
  for (const TuneConstraint& c : spec_.constraints) constraint_runs_.push_back(addRuns(c.runs, c.metric, runs_));
  for (const ObjectiveTerm& t : spec_.validation)
    validation_term_runs_.push_back(addRuns(t.runs, t.metric, validation_runs_));
}

std::vector<std::size_t> Evaluator::addRuns(const RunSet& set, const std::string& metric, std::vector<RunSpec>& runs) {
  std::vector<std::size_t> indices;
  for (const std::string& track : set.tracks)
    for (double mu : set.mu)
      for (int gear : set.gears)
        for (double aggr : set.aggressiveness) {
          RunSettings rs;
          rs.manoeuvre = set.manoeuvre;
          rs.track = track;
          rs.mu = mu;
          rs.gear = gear;
          rs.aggressiveness = aggr;
          rs.speed_kmh = set.speed_kmh;
          rs.laps = set.laps;
          rs.find_max_speed = set.find_max_speed;
          rs.car = spec_.car;
          rs.telemetry_hz = 0;  // a tune keeps numbers, not traces
          rs.wall_limit_s = settings_.run_wall_limit_s;
          const std::string label = runLabel(rs);
          // A run both a term and a constraint measure (the race's lap time and its β) runs once.
          std::size_t i = 0;
          while (i < runs.size() && !(runs[i].label == label && runs[i].metric == metric)) ++i;
          if (i == runs.size()) runs.push_back({rs, label, metric});
          indices.push_back(i);
        }
  return indices;
}

std::size_t Evaluator::runsPerEvaluation() const {
  std::set<std::string> labels;
  for (const RunSpec& r : runs_) labels.insert(r.label);
  return labels.size();
}

esp::ModeSettings Evaluator::candidateMode(const std::vector<double>& values) const {
  std::vector<std::pair<std::string, double>> set;
  for (std::size_t i = 0; i < values.size(); ++i) set.emplace_back(spec_.parameters[i].key, values[i]);
  esp::ModeSettings m = esp::withModeValues(spec_.base, set, spec_.file);
  return m;
}

bool Evaluator::runAll(const esp::ModeSettings& mode, const std::vector<RunSpec>& runs, std::vector<RunOutcome>& out,
                       const std::atomic<bool>* stop) {
  out.assign(runs.size(), RunOutcome{});
  const auto shared_mode = std::make_shared<const esp::ModeSettings>(mode);
  // The same run with several metrics (a term and a constraint) is simulated once.
  std::map<std::string, std::size_t> first_of_label;
  std::vector<std::size_t> simulate;  // indices of runs to simulate
  std::vector<std::size_t> copy_from(runs.size());
  for (std::size_t i = 0; i < runs.size(); ++i) {
    auto [it, fresh] = first_of_label.emplace(runs[i].label, simulate.size());
    if (fresh) simulate.push_back(i);
    copy_from[i] = it->second;
  }
  std::vector<RunResult> results(simulate.size());
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stopped{false};
  std::mutex error_mutex;
  std::exception_ptr error;
  auto worker = [&] {
    for (std::size_t k; (k = next.fetch_add(1)) < simulate.size();) {
      if (stop && stop->load()) {
        stopped = true;
        return;
      }
      RunSettings rs = runs[simulate[k]].settings;
      rs.mode_settings = shared_mode;
      try {
        results[k] = runManoeuvre(rs, library_);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        return;
      }
    }
  };
  const int jobs = std::max(1, std::min<int>(settings_.jobs, int(simulate.size())));
  std::vector<std::thread> threads;
  for (int t = 1; t < jobs; ++t) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  if (error) std::rethrow_exception(error);
  if (stopped) return false;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const RunResult& r = results[copy_from[i]];
    RunOutcome& o = out[i];
    o.label = runs[i].label;
    if (!r.completed) {
      o.failure = r.failure.empty() ? "did not complete" : r.failure;
      continue;
    }
    const std::optional<double> v = metricValue(r, runs[i].metric);
    if (!v || !std::isfinite(*v))
      o.failure = "the run did not measure " + runs[i].metric;
    else
      o.value = *v;
  }
  return true;
}

void Evaluator::combine(const std::vector<ObjectiveTerm>& terms, const std::vector<std::vector<std::size_t>>& term_runs,
                        const std::vector<RunOutcome>& outcomes, Evaluation& out) const {
  out.objective = 0;
  for (std::size_t t = 0; t < terms.size(); ++t) {
    MeasuredValue m;
    m.label = terms[t].label;
    double sum = 0;
    for (std::size_t i : term_runs[t]) {
      m.runs.push_back(outcomes[i]);
      if (!outcomes[i].failure.empty() && out.failure.empty())
        out.failure = outcomes[i].label + ": " + outcomes[i].failure;
      sum += outcomes[i].value;
    }
    m.value = sum / double(term_runs[t].size());
    out.objective += (terms[t].maximise ? -1 : 1) * terms[t].weight * m.value / terms[t].scale;
    out.terms.push_back(std::move(m));
  }
}

bool Evaluator::evaluate(const std::vector<double>& values, Evaluation& out, const std::atomic<bool>* stop) {
  const auto t0 = std::chrono::steady_clock::now();
  out.values = values;
  out.terms.clear();
  out.constraints.clear();
  out.violations.assign(spec_.constraints.size(), 0.0);
  out.failure.clear();
  esp::ModeSettings mode = spec_.base;
  if (!values.empty()) {
    try {
      mode = candidateMode(values);
    } catch (const esplab::LoadError& e) {
      // A point inside the bounds can still break a rule between keys (ABS re-apply slip
      // below release slip): an infeasible candidate, not a bad spec.
      out.failure = "mode rule: " + e.where() + ": " + e.reason();
    }
  }
  std::vector<RunOutcome> outcomes;
  if (out.failure.empty() && !runAll(mode, runs_, outcomes, stop)) return false;
  if (out.failure.empty()) {
    combine(spec_.objective, term_runs_, outcomes, out);
    for (std::size_t c = 0; c < spec_.constraints.size(); ++c) {
      const TuneConstraint& k = spec_.constraints[c];
      MeasuredValue m;
      m.label = k.label;
      m.value = k.at_most ? -HUGE_VAL : HUGE_VAL;
      for (std::size_t i : constraint_runs_[c]) {
        m.runs.push_back(outcomes[i]);
        if (!outcomes[i].failure.empty() && out.failure.empty())
          out.failure = outcomes[i].label + ": " + outcomes[i].failure;
        m.value = k.at_most ? std::max(m.value, outcomes[i].value) : std::min(m.value, outcomes[i].value);
      }
      out.violations[c] = (k.at_most ? m.value - k.limit : k.limit - m.value) / k.scale;
      out.constraints.push_back(std::move(m));
    }
  }
  const OptimiserSettings& o = spec_.optimiser;
  if (!out.failure.empty()) {
    // A physics failure or a broken rule: no measurement to rank, so a fixed bad value that any
    // working candidate beats, every constraint counted as violated by one unit.
    out.objective = o.failed_objective;
    for (double& v : out.violations) v = 1;
  }
  out.violation = 0;
  for (double v : out.violations) out.violation += std::max(0.0, v);
  out.penalised = out.objective + o.penalty_weight * out.violation;
  out.feasible = out.failure.empty() && out.violation <= 0;
  out.wall_s = seconds(t0);
  return true;
}

bool Evaluator::validate(const std::vector<double>& values, Evaluation& out, const std::atomic<bool>* stop) {
  const auto t0 = std::chrono::steady_clock::now();
  out.values = values;
  out.stage = "validation";
  out.terms.clear();
  out.constraints.clear();
  out.violations.clear();
  out.failure.clear();
  const esp::ModeSettings mode = values.empty() ? spec_.base : candidateMode(values);
  std::vector<RunOutcome> outcomes;
  if (!runAll(mode, validation_runs_, outcomes, stop)) return false;
  combine(spec_.validation, validation_term_runs_, outcomes, out);
  out.violation = 0;
  out.penalised = out.objective;
  out.feasible = out.failure.empty();
  out.wall_s = seconds(t0);
  return true;
}

namespace {
nlohmann::json measuredJson(const MeasuredValue& m) {
  nlohmann::json runs = nlohmann::json::array();
  for (const RunOutcome& r : m.runs) {
    nlohmann::json j = {{"run", r.label}};
    if (r.failure.empty()) j["value"] = r.value;
    else j["failure"] = r.failure;
    runs.push_back(j);
  }
  nlohmann::json j = {{"label", m.label}, {"runs", runs}};
  if (std::isfinite(m.value)) j["value"] = m.value;
  return j;
}
MeasuredValue measuredFromJson(const nlohmann::json& j) {
  MeasuredValue m;
  m.label = j.at("label").get<std::string>();
  m.value = j.contains("value") ? j.at("value").get<double>() : NAN;
  for (const auto& r : j.at("runs")) {
    RunOutcome o;
    o.label = r.at("run").get<std::string>();
    o.value = r.value("value", 0.0);
    o.failure = r.value("failure", std::string());
    m.runs.push_back(o);
  }
  return m;
}
}  // namespace

nlohmann::json toJson(const Evaluation& e, const TuneSpec& spec) {
  nlohmann::json params = nlohmann::json::object();
  for (std::size_t i = 0; i < e.values.size() && i < spec.parameters.size(); ++i)
    params[spec.parameters[i].key] = e.values[i];
  nlohmann::json terms = nlohmann::json::array(), constraints = nlohmann::json::array();
  for (const MeasuredValue& m : e.terms) terms.push_back(measuredJson(m));
  for (const MeasuredValue& m : e.constraints) constraints.push_back(measuredJson(m));
  nlohmann::json j = {{"index", e.index},         {"stage", e.stage},         {"parameters", params},
                      {"values", e.values},       {"unit_point", e.unit_point}, {"objective", e.objective},
                      {"violations", e.violations}, {"violation", e.violation}, {"penalised", e.penalised},
                      {"feasible", e.feasible},   {"terms", terms},           {"constraints", constraints},
                      {"wall_s", e.wall_s}};
  if (!e.failure.empty()) j["failure"] = e.failure;
  return j;
}

Evaluation evaluationFromJson(const nlohmann::json& j) {
  Evaluation e;
  e.index = j.at("index").get<int>();
  e.stage = j.at("stage").get<std::string>();
  e.values = j.at("values").get<std::vector<double>>();
  e.unit_point = j.at("unit_point").get<std::vector<double>>();
  e.objective = j.at("objective").get<double>();
  e.violations = j.at("violations").get<std::vector<double>>();
  e.violation = j.at("violation").get<double>();
  e.penalised = j.at("penalised").get<double>();
  e.feasible = j.at("feasible").get<bool>();
  e.failure = j.value("failure", std::string());
  e.wall_s = j.at("wall_s").get<double>();
  for (const auto& t : j.at("terms")) e.terms.push_back(measuredFromJson(t));
  for (const auto& c : j.at("constraints")) e.constraints.push_back(measuredFromJson(c));
  return e;
}

}  // namespace game::tune

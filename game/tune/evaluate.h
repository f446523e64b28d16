#pragma once
// One evaluation of a tune candidate: the base mode with the searched keys set, every distinct
// run of the objective terms and constraints (run once each, in parallel over `jobs` threads,
// each run single-threaded and deterministic), then the terms' means, the constraints' worst
// values, the objective and the constraint violation. The result does not depend on `jobs`:
// runs land in fixed slots and are combined in spec order.
#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "esp/mode.h"
#include "game/manoeuvres/manoeuvres.h"
#include "game/manoeuvres/track_library.h"
#include "game/tune/spec.h"

namespace game::tune {

// One run's outcome as the tune keeps it.
struct RunOutcome {
  std::string label;     // "accel mu 0.4 aggr 1.00", …
  std::string failure;   // "" if the run completed and measured the metric
  double value = 0;      // the metric's value [metric unit]; meaningless when failure is set
};

struct MeasuredValue {
  std::string label;             // the term's or constraint's label
  double value = 0;              // term: mean over runs; constraint: the worst run [metric unit]
  std::vector<RunOutcome> runs;
};

struct Evaluation {
  int index = 0;                 // order of evaluation in the tune [-]
  std::string stage;             // "baseline", "global", "local", "validation"
  std::vector<double> values;    // searched keys [their units], in spec order (empty: the base mode)
  std::vector<double> unit_point;// the optimiser's point in [0, 1]^n (empty for baseline)
  std::vector<MeasuredValue> terms;
  std::vector<MeasuredValue> constraints;
  double objective = 0;          // sum of signed weighted terms (failed_objective when failed) [-]
  std::vector<double> violations;// per constraint, in its scale: > 0 violated [-]
  double violation = 0;          // sum of positive violations [-]
  double penalised = 0;          // objective + penalty_weight * violation: what a stage without
                                 // constraint handling minimises [-]
  bool feasible = false;         // every run completed and every constraint holds
  std::string failure;           // the first failed run's reason ("" if none)
  double wall_s = 0;             // [s]
};

struct EvaluatorSettings {
  int jobs = 1;                  // worker threads for the runs of one evaluation [-]
  double run_wall_limit_s = 600; // watchdog of one run [s] (a pathological candidate only)
};

class Evaluator {
 public:
  Evaluator(const TuneSpec& spec, EvaluatorSettings settings, TrackLibrary& library);

  // The candidate's mode: the base mode with `values` set, through the mode loader's checks.
  // Throws esplab::LoadError naming the mode key when a value breaks a mode-file rule.
  esp::ModeSettings candidateMode(const std::vector<double>& values) const;

  // Runs the candidate (values empty: the base mode itself) on the objective terms and
  // constraints. A run that fails, or a mode-file rule the candidate breaks, makes the
  // evaluation infeasible with the reason kept; bad input (a track file that does not load)
  // throws. `stop` set: returns false without a result (interrupted before it finished).
  bool evaluate(const std::vector<double>& values, Evaluation& out, const std::atomic<bool>* stop = nullptr);

  // The validation terms for a candidate (values empty: the base mode).
  bool validate(const std::vector<double>& values, Evaluation& out, const std::atomic<bool>* stop = nullptr);

  // Simulations per evaluation (a run both a term and a constraint measure counts once) [-].
  std::size_t runsPerEvaluation() const;

 private:
  struct RunSpec {
    RunSettings settings;
    std::string label;
    std::string metric;
  };
  // Run indices of each term / constraint.
  std::vector<std::size_t> addRuns(const RunSet& set, const std::string& metric, std::vector<RunSpec>& runs);
  bool runAll(const esp::ModeSettings& mode, const std::vector<RunSpec>& runs, std::vector<RunOutcome>& out,
              const std::atomic<bool>* stop);
  void combine(const std::vector<ObjectiveTerm>& terms, const std::vector<std::vector<std::size_t>>& term_runs,
               const std::vector<RunOutcome>& outcomes, Evaluation& out) const;

  const TuneSpec& spec_;
  EvaluatorSettings settings_;
  TrackLibrary& library_;
  std::vector<RunSpec> runs_;             // distinct runs of terms and constraints
  std::vector<std::vector<std::size_t>> term_runs_, constraint_runs_;
  std::vector<RunSpec> validation_runs_;
  std::vector<std::vector<std::size_t>> validation_term_runs_;
};

nlohmann::json toJson(const Evaluation& e, const TuneSpec& spec);
// Reads an evaluation back from tune's journal (throws nlohmann::json::exception on a broken entry).
Evaluation evaluationFromJson(const nlohmann::json& j);

}  // namespace game::tune

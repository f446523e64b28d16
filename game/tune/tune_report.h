#pragma once
// The tune's report.html and plots: parameters base → tuned, before/after tables for every
// objective term, constraint and validation term (per run), a convergence plot (each
// evaluation's objective and the best so far) and a parameter-sensitivity plot (the objective of
// every working evaluation against each parameter's position in its range).
#include <deque>
#include <string>

#include "game/tune/evaluate.h"
#include "game/tune/spec.h"

namespace game::tune {

struct TuneReportInput {
  const TuneSpec& spec;
  const std::deque<Evaluation>& evaluations;
  const Evaluation& baseline;
  const Evaluation& best;
  const Evaluation* validation_before;  // nullptr: no validation set
  const Evaluation* validation_after;
  std::string mode_file;
  bool plots = true;
  bool base_kept = false;                // `best` is the base mode: no candidate beat it
  const Evaluation* best_candidate = nullptr;  // the optimiser's best (nullptr: none ran)
};

// Writes DIR/report.html and DIR/plots/{convergence,sensitivity}.{png,svg}.
void writeTuneReport(const TuneReportInput& in, const std::string& dir);

}  // namespace game::tune

#pragma once
// One run of a batch as the report sees it: the matrix cell that asked for it and the result
// it produced (or the reason it failed).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "game/manoeuvres/manoeuvres.h"
#include "game/sim/run_result.h"

namespace game {

// One cell of the matrix.
struct RunSpec {
  std::string id;     // file-name-safe and unique: "brake-abs-g2", "race-normal-a1.08"
  std::string label;  // column heading: "abs, 2nd gear"
  RunSettings settings;
};

// A finished (or failed, or resumed) run as the report sees it.
struct RunRecord {
  RunSpec spec;
  nlohmann::json result;    // toJson(RunResult) without `timing`, plus id and label
  nlohmann::json timing;    // {wall_s, simulated_s, realtime_factor}
  std::vector<TelemetrySample> telemetry;
  bool resumed = false;     // loaded from a previous invocation's files
  bool ok() const;          // completed and no failure
  std::string failure() const;
};

// What a batch did, for its report.
struct CompareSummary {
  std::string out_dir;
  int runs = 0;              // in the matrix
  int executed = 0;          // run by this invocation
  int resumed = 0;           // taken from the resume folder
  int failed = 0;            // threw or ended with completed = false
  bool interrupted = false;  // SIGINT/SIGTERM: stopped early, resume with --resume out_dir
  bool out_of_space = false; // the disk filled: stopped early, resume with --resume out_dir
  double simulated_s = 0;    // of the runs executed now [s]
  double run_wall_s = 0;     // sum of those runs' wall times [s]
  double wall_s = 0;         // of the whole batch, plots included [s]
  int videos = 0;            // side-by-side videos written (compare --video)
  int video_errors = 0;      // manoeuvres whose video could not be made (the report says why)
  double video_wall_s = 0;   // wall time spent making videos, included in wall_s [s]
};

}  // namespace game

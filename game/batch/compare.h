#pragma once
// `esplab compare`: the thesis's comparison (chapter 2.6) reproduced. A matrix of runs
// (manoeuvre x mode x gear / TCS slip / driver aggressiveness) runs in parallel, one
// single-threaded run per worker, and lands in an output folder:
//
//   DIR/results.json        array of run objects (toJson without `timing`, plus `id`, `label`),
//                           in matrix order: identical for any --jobs
//   DIR/results.csv         one row per run
//   DIR/timing.json         per-run wall time and real-time factor, totals (varies run to run)
//   DIR/report.html         tables beside the thesis's, plots, links to every file
//   DIR/runs/<id>.json      the run's full JSON (with timing); its presence marks the run done
//   DIR/telemetry/<id>.csv  telemetry, header = telemetryColumns()
//   DIR/mat/<id>.mat        the thesis logger's variables (game/mat_writer.h)
//   DIR/plots/<manoeuvre>-<signal>.{png,svg}
//
// Every file appears atomically; `resume_dir` skips runs whose runs/<id>.json exists.
#include <atomic>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "game/manoeuvres/manoeuvres.h"
#include "game/manoeuvres/track_library.h"
#include "game/report/run_record.h"
#include "game/sim/run_result.h"

namespace game {

struct CompareSettings {
  std::vector<std::string> manoeuvres;  // subset of the default matrix, in its order; empty = all
  std::vector<std::string> modes;       // replaces each manoeuvre's mode list; empty = defaults
  std::vector<double> aggressiveness;   // path-driver factors [-]; empty = 0.95 and 1.08 for race,
                                        // the manoeuvre's default elsewhere
  int jobs = 0;                         // worker threads; 0 = hardware concurrency
  std::string out_dir;                  // "" = out/compare-<YYYY-MM-DD>
  std::string resume_dir;               // finish this folder's batch ("" = fresh); overrides out_dir
  std::string db_path;                  // lap book file; "" = defaultLapBookPath()
  bool lap_book = true;                 // store every run in the lap book
  double telemetry_hz = 100;            // telemetry rate [Hz]; 0 = no telemetry, .mat or plots
  bool plots = true;                    // PNG + SVG plots (need telemetry)
  bool mat_files = true;                // per-run MATLAB files (need telemetry)
  bool quick = false;                   // tests: 20 Hz telemetry, 1 race lap
  bool progress = true;                 // progress on stderr (bar on a terminal, lines otherwise)
  bool print_tables = true;             // the per-manoeuvre tables on `out`
  // Per-run watchdog [s of wall time]: a run past it fails with a reason and the batch goes on.
  // A race lap takes about 1 s here and the longest run (a limit search) under a minute.
  double wall_limit_s = 600;
};


// The default matrix (issue 6), narrowed or widened by the settings. Throws
// std::invalid_argument for an unknown manoeuvre; modes are checked by loading them
// (esplab::LoadError).
std::vector<RunSpec> buildMatrix(const CompareSettings& settings);

using RunFunction = std::function<RunResult(const RunSettings&, TrackLibrary&)>;

// Runs the batch with `run` (runManoeuvre in the CLI; tests may pass a synthetic one), writes
// the output folder and prints tables and totals on `out`, progress on `err`.
// `stop` may be set from another thread (or a signal handler) to stop after the runs in flight.
CompareSummary runCompare(const CompareSettings& settings, TrackLibrary& library, const RunFunction& run, std::ostream& out,
                          std::ostream& err, const std::atomic<bool>* stop = nullptr);

}  // namespace game

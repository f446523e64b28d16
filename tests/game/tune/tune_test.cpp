// A tiny tune (short stops, a handful of evaluations): reproducible for any --jobs, resumable
// from an interrupted journal with the same result, and its tuned mode file loads and gives
// the tune's own numbers (game/tune/tune.cpp).
#include "game/tune/tune.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "esp/mode.h"
#include "game/manoeuvres/manoeuvres.h"
#include "game/manoeuvres/track_library.h"
#include "game/tune/metrics.h"

namespace {

namespace fs = std::filesystem;
using namespace game::tune;

// Two ABS keys on two 50 km/h stops (about 20 m each, ~1.5 s simulated): a second of work.
const std::string kSpec = R"({
  "description": "test: ABS release slip and pressure drop on short stops",
  "base_mode": "abs",
  "parameters": [
    {"key": "abs.slip_release_pct", "min": 8, "max": 25},
    {"key": "abs.pressure_drop_per_s", "min": 1, "max": 20, "log_scale": true}
  ],
  "objective": [
    {"manoeuvre": "brake", "mu": [0.4, 1.0], "speed_kmh": 50, "metric": "distance_ratio"}
  ],
  "constraints": [
    {"manoeuvre": "brake", "mu": [1.0], "speed_kmh": 50, "metric": "max_lock_duration_s", "max": 0.2}
  ],
  "validation": [
    {"manoeuvre": "brake", "mu": [0.7], "speed_kmh": 50, "metric": "stopping_distance_m"}
  ],
  "optimiser": {
    "global": {"algorithm": "GN_CRS2_LM", "evaluations": 6},
    "local": {"algorithm": "LN_BOBYQA", "evaluations": 4},
    "seed": 7
  }
})";

fs::path tempDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("esplab_tune_test_" + name);
  fs::remove_all(p);
  return p;
}

TuneSummary tune(const fs::path& dir, int jobs, bool resume = false) {
  const TuneSpec spec = parseTuneSpec(kSpec, "tiny.json", registryCatalogue());
  TuneSettings s;
  s.out_dir = dir.string();
  s.jobs = jobs;
  s.resume = resume;
  s.progress = false;
  s.plots = false;
  std::ostringstream err;
  return runTune(spec, kSpec, s, err);
}

std::vector<std::string> journalLines(const fs::path& dir) {
  std::ifstream in(dir / "evaluations.jsonl");
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

// What must agree between two tunes: everything but the wall times.
nlohmann::json withoutTimes(const std::string& line) {
  nlohmann::json j = nlohmann::json::parse(line);
  j.erase("wall_s");
  return j;
}

TEST(Tune, SameResultForAnyJobsAndFromAResumedJournal) {
  const fs::path one = tempDir("jobs1"), two = tempDir("jobs2"), resumed = tempDir("resumed");
  const TuneSummary a = tune(one, 1);
  const TuneSummary b = tune(two, 2);
  // 1 baseline + 6 global + up to 4 local (BOBYQA may converge first) + 2 validation.
  EXPECT_GE(a.evaluations, 10);
  EXPECT_LE(a.evaluations, 13);
  const auto la = journalLines(one), lb = journalLines(two);
  ASSERT_EQ(la.size(), std::size_t(a.evaluations));
  ASSERT_EQ(la.size(), lb.size());
  for (std::size_t i = 0; i < la.size(); ++i) EXPECT_EQ(withoutTimes(la[i]), withoutTimes(lb[i])) << "evaluation " << i;
  EXPECT_EQ(a.best.values, b.best.values);

  // An interrupted tune leaves the spec and a journal of the evaluations done, the last line
  // maybe cut by a kill: resuming gives the uninterrupted tune's evaluations and result.
  fs::create_directories(resumed);
  fs::copy_file(one / "spec.json", resumed / "spec.json");
  fs::copy_file(one / "tune.json", resumed / "tune.json");
  {
    std::ofstream j(resumed / "evaluations.jsonl");
    for (std::size_t i = 0; i < 5; ++i) j << la[i] << "\n";
    j << la[5].substr(0, la[5].size() / 2);  // cut mid-line
  }
  const TuneSummary c = tune(resumed, 2, true);
  EXPECT_EQ(c.replayed, 5);
  const auto lc = journalLines(resumed);
  ASSERT_EQ(lc.size(), la.size());
  for (std::size_t i = 0; i < la.size(); ++i) EXPECT_EQ(withoutTimes(la[i]), withoutTimes(lc[i])) << "evaluation " << i;
  EXPECT_EQ(a.best.values, c.best.values);
  std::ifstream m1(a.mode_file), m2(c.mode_file);
  std::stringstream s1, s2;
  s1 << m1.rdbuf();
  s2 << m2.rdbuf();
  EXPECT_EQ(s1.str(), s2.str());

  // The tuned mode file is usable at once and gives the tune's own value.
  const esp::ModeSettings tuned = esp::loadMode(a.mode_file);
  EXPECT_DOUBLE_EQ(tuned.abs.slip_release * 100, a.best.values[0]);
  game::RunSettings rs;
  rs.manoeuvre = "brake";
  rs.mode = a.mode_file;
  rs.mu = 1.0;
  rs.speed_kmh = 50;
  rs.telemetry_hz = 0;
  game::TrackLibrary library;
  const game::RunResult r = game::runManoeuvre(rs, library);
  ASSERT_TRUE(r.completed) << r.failure;
  ASSERT_EQ(a.best.terms.size(), 1u);
  EXPECT_EQ(*metricValue(r, "distance_ratio"), a.best.terms[0].runs[1].value);
  EXPECT_TRUE(fs::exists(one / "tune.json"));
  EXPECT_TRUE(fs::exists(one / "report.html"));
}

TEST(Tune, AStopBeforeTheFirstEvaluationLeavesAResumableFolder) {
  const fs::path dir = tempDir("stopped");
  const TuneSpec spec = parseTuneSpec(kSpec, "tiny.json", registryCatalogue());
  TuneSettings s;
  s.out_dir = dir.string();
  s.progress = false;
  std::atomic<bool> stop{true};
  std::ostringstream err;
  const TuneSummary t = runTune(spec, kSpec, s, err, &stop);
  EXPECT_TRUE(t.interrupted);
  EXPECT_EQ(t.evaluations, 0);
  EXPECT_TRUE(t.mode_file.empty());
  EXPECT_TRUE(fs::exists(tuneSpecPath(dir.string())));
  EXPECT_EQ(nlohmann::json::parse(std::ifstream(dir / "tune.json"))["status"], "interrupted");
}

}  // namespace

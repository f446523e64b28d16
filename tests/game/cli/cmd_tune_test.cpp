// `esplab tune` from the command line: a bad spec exits 2 with one line naming the file, the key
// path and the problem; a tiny tune exits 0 and writes a mode file `esplab run --mode` takes.
#include <gtest/gtest.h>

#include <fstream>

#include "tests/game/cli/cli_runner.h"

namespace {

TEST(CliTune, BadSpecExitsTwoNamingFileAndKeyPath) {
  const auto dir = cli_test::tempDir("tune_bad");
  const auto spec = dir / "bad.json";
  std::ofstream(spec) << R"({"base_mode": "abs", "parameters": [{"key": "abs.slip_release_pct", "min": 1, "max": 20}],
    "objective": [{"manoeuvre": "brake", "metric": "distance_ratio"}],
    "optimiser": {"local": {"algorithm": "LN_BOBYQA", "evaluations": 3}}})";
  const cli_test::Outcome o = cli_test::esplab("tune " + spec.string() + " --out " + (dir / "out").string());
  EXPECT_EQ(o.code, 2) << o.output;
  EXPECT_NE(o.output.find(spec.string() + ": parameters[0].min: value 1 out of range [2, 60]"), std::string::npos)
      << o.output;
  EXPECT_EQ(std::count(o.output.begin(), o.output.end(), '\n'), 1) << o.output;
}

TEST(CliTune, TinyTuneWritesAModeFileRunAccepts) {
  const auto dir = cli_test::tempDir("tune_tiny");
  const auto spec = dir / "tiny.json";
  std::ofstream(spec) << R"({"base_mode": "abs", "parameters": [{"key": "abs.slip_release_pct", "min": 10, "max": 20},
      {"key": "abs.hold_time_s", "min": 0, "max": 0.1}],
    "objective": [{"manoeuvre": "brake", "mu": [1.0], "speed_kmh": 40, "metric": "distance_ratio"}],
    "optimiser": {"local": {"algorithm": "LN_BOBYQA", "evaluations": 3}}})";
  const cli_test::Outcome o = cli_test::esplab("tune -q " + spec.string() + " --out " + (dir / "out").string());
  ASSERT_EQ(o.code, 0) << o.output;
  const auto mode = dir / "out" / "abs-tiny.json";
  ASSERT_TRUE(std::filesystem::exists(mode)) << o.output;
  const cli_test::Outcome run = cli_test::esplab("run -m brake --mu 1 --speed-kmh 40 --no-lap-book --mode " + mode.string());
  EXPECT_EQ(run.code, 0) << run.output;
}

// The base mode beats every candidate (a pressure-drop box above the base's 4 per s: see
// tests/game/tune/tune_test.cpp): exit 0, stdout says the base mode was kept.
TEST(CliTune, ABaseModeNoCandidateBeatsIsKeptAndExitsZero) {
  const auto dir = cli_test::tempDir("tune_base_best");
  const auto spec = dir / "base-best.json";
  std::ofstream(spec) << R"({"base_mode": "abs", "parameters": [{"key": "abs.pressure_drop_per_s", "min": 30, "max": 100}],
    "objective": [{"manoeuvre": "brake", "mu": [1.0], "speed_kmh": 50, "metric": "distance_ratio"}],
    "optimiser": {"local": {"algorithm": "LN_BOBYQA", "evaluations": 2}}})";
  const cli_test::Outcome o = cli_test::esplab("tune -q --no-plots " + spec.string() + " --out " + (dir / "out").string());
  EXPECT_EQ(o.code, 0) << o.output;
  EXPECT_NE(o.output.find("the base mode was best; no candidate beat it"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("abs.pressure_drop_per_s = 4\n"), std::string::npos) << o.output;
}

TEST(CliTune, DamagedJournalOnResumeExitsTwoNamingFileAndLine) {
  const auto dir = cli_test::tempDir("tune_damaged");
  const auto spec = dir / "tiny.json";
  std::ofstream(spec) << R"({"base_mode": "abs", "parameters": [{"key": "abs.slip_release_pct", "min": 10, "max": 20}],
    "objective": [{"manoeuvre": "brake", "mu": [1.0], "speed_kmh": 40, "metric": "distance_ratio"}],
    "optimiser": {"local": {"algorithm": "LN_BOBYQA", "evaluations": 2}}})";
  const auto out = dir / "out";
  ASSERT_EQ(cli_test::esplab("tune -q --no-plots " + spec.string() + " --out " + out.string()).code, 0);
  std::ofstream(out / "evaluations.jsonl", std::ios::app) << "{\"index\": 3, \"stage\": 7}\n";
  const cli_test::Outcome o = cli_test::esplab("tune -q --resume " + out.string());
  EXPECT_EQ(o.code, 2) << o.output;
  EXPECT_NE(o.output.find((out / "evaluations.jsonl").string() + ": line "), std::string::npos) << o.output;
  EXPECT_EQ(std::count(o.output.begin(), o.output.end(), '\n'), 1) << o.output;
}

}  // namespace

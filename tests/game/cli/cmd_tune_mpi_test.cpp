// `mpirun -np N esplab tune` (game/tune/mpi_tune.h): rank 0 tunes as a local run does and the
// other ranks run its evaluations' runs, so the tuned mode file is the local run's byte for byte
// and the journal and tune.json hold the same evaluations in the same order (wall times aside);
// a bad spec, a missing one or a damaged journal exits 2 from every rank without hanging; a
// SIGTERM to mpirun (what Ctrl-C does) leaves a folder that --resume finishes into the same
// result. Skipped when the build has no MPI (CMake option ESPLAB_MPI found no libopenmpi-dev).
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/game/cli/cli_runner.h"

namespace {

namespace fs = std::filesystem;

#ifdef ESPLAB_MPIEXEC
constexpr const char* kMpiexec = ESPLAB_MPIEXEC;
#else
constexpr const char* kMpiexec = "";
#endif

// As root Open MPI refuses to start without both variables; as another user they change nothing.
// Open MPI frees little at MPI_Finalize, and its plugins are unloaded by then, so LeakSanitizer
// (the sanitizer build) can neither suppress nor attribute those leaks: leak checks are off for
// the ranks only, address and undefined-behaviour checks stay on.
const std::string kMpiEnv = "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 ASAN_OPTIONS=detect_leaks=0";

std::string mpirun(int ranks) {
  // --oversubscribe: more ranks than cores is allowed (CI's machine has 2); timeout: a hang fails
  // the test instead of holding ctest until its own limit.
  return kMpiEnv + " timeout 120 " + kMpiexec + " -np " + std::to_string(ranks) + " --oversubscribe " +
         cli_test::binary();
}

// Search and validation runs, a constraint sharing a run with the objective: both run lists and
// a task giving two metrics; a run set in another mode (a worker sets the candidate's values in
// `ice` from the candidate it was sent). Three stops per evaluation, 1 + GLOBAL + 3 + 2
// evaluations at most.
const std::string kSpecText = R"({
  "description": "test: MPI equals local",
  "base_mode": "abs",
  "parameters": [
    {"key": "abs.slip_release_pct", "min": 8, "max": 25},
    {"key": "abs.pressure_drop_per_s", "min": 1, "max": 20, "log_scale": true}
  ],
  "objective": [{"manoeuvre": "brake", "mu": [0.4, 1.0], "speed_kmh": SPEED, "metric": "distance_ratio"},
                {"manoeuvre": "brake", "mu": [0.4], "speed_kmh": SPEED, "mode": "ice", "metric": "distance_ratio"}],
  "constraints": [{"manoeuvre": "brake", "mu": [1.0], "speed_kmh": SPEED, "metric": "max_lock_duration_s", "max": 0.2}],
  "validation": [{"manoeuvre": "brake", "mu": [0.7], "speed_kmh": SPEED, "metric": "stopping_distance_m"}],
  "optimiser": {"global": {"algorithm": "GN_CRS2_LM", "evaluations": GLOBAL},
                "local": {"algorithm": "LN_BOBYQA", "evaluations": 3}, "seed": 11}
})";

// The spec with its stops from `speed_kmh` and `global` evaluations in the global stage.
std::string spec(int speed_kmh, int global = 5) {
  std::string s = kSpecText;
  for (std::size_t at; (at = s.find("SPEED")) != std::string::npos;) s.replace(at, 5, std::to_string(speed_kmh));
  s.replace(s.find("GLOBAL"), 6, std::to_string(global));
  return s;
}

// What must agree between two tunes of one spec: everything but wall times.
nlohmann::json withoutTimes(nlohmann::json j) {
  j.erase("wall_s");
  return j;
}

std::vector<nlohmann::json> journal(const fs::path& dir) {
  std::ifstream in(dir / "evaluations.jsonl");
  std::vector<nlohmann::json> out;
  for (std::string l; std::getline(in, l);) out.push_back(withoutTimes(nlohmann::json::parse(l)));
  return out;
}

nlohmann::json tuneEvaluations(const fs::path& dir) {
  nlohmann::json evals = nlohmann::json::parse(std::ifstream(dir / "tune.json"))["evaluations"];
  for (auto& e : evals) e = withoutTimes(e);
  return evals;
}

void expectSameTune(const fs::path& local, const fs::path& other) {
  const std::string mode_local = cli_test::slurp(local / "abs-spec.json");
  ASSERT_FALSE(mode_local.empty());
  EXPECT_EQ(mode_local, cli_test::slurp(other / "abs-spec.json"));
  const auto a = journal(local), b = journal(other);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]) << "evaluation " << i;
  EXPECT_EQ(tuneEvaluations(local), tuneEvaluations(other));
  const auto ta = nlohmann::json::parse(std::ifstream(local / "tune.json"));
  const auto tb = nlohmann::json::parse(std::ifstream(other / "tune.json"));
  EXPECT_EQ(ta["best_index"], tb["best_index"]);
  EXPECT_EQ(ta["parameters"], tb["parameters"]);
}

class CliTuneMpi : public ::testing::Test {
 protected:
  void SetUp() override {
    if (std::string(kMpiexec).empty()) GTEST_SKIP() << "built without MPI (ESPLAB_MPI off or libopenmpi-dev missing)";
    dir_ = cli_test::tempDir("tune_mpi_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    spec_ = dir_ / "spec.json";
    std::ofstream(spec_) << spec(40);
  }
  fs::path dir_, spec_;
};

TEST_F(CliTuneMpi, SameModeFileAndEvaluationsAsTheLocalRun) {
  const cli_test::Outcome local =
      cli_test::esplab("tune -q --no-plots --jobs 2 " + spec_.string() + " --out " + (dir_ / "local").string());
  ASSERT_EQ(local.code, 0) << local.output;
  const cli_test::Outcome two =
      cli_test::shell(mpirun(2) + " tune -q --no-plots " + spec_.string() + " --out " + (dir_ / "np2").string());
  ASSERT_EQ(two.code, 0) << two.output;
  expectSameTune(dir_ / "local", dir_ / "np2");
  // Two workers: results come back in any order and still land in their slots.
  const cli_test::Outcome three =
      cli_test::shell(mpirun(3) + " tune -q --no-plots " + spec_.string() + " --out " + (dir_ / "np3").string());
  ASSERT_EQ(three.code, 0) << three.output;
  expectSameTune(dir_ / "local", dir_ / "np3");
  const auto totals = nlohmann::json::parse(std::ifstream(dir_ / "np3" / "tune.json"))["totals"];
  EXPECT_EQ(totals["backend"], "2 MPI worker ranks");
}

TEST_F(CliTuneMpi, BadInputExitsTwoFromEveryRankWithOneMessage) {
  // A bound outside the mode file's range: every rank parses the spec and fails alike.
  const fs::path bad = dir_ / "bad.json";
  std::ofstream(bad) << R"({"base_mode": "abs", "parameters": [{"key": "abs.slip_release_pct", "min": 1, "max": 20}],
    "objective": [{"manoeuvre": "brake", "metric": "distance_ratio"}],
    "optimiser": {"local": {"algorithm": "LN_BOBYQA", "evaluations": 3}}})";
  const cli_test::Outcome o = cli_test::shell(mpirun(2) + " tune " + bad.string() + " --out " + (dir_ / "o").string());
  EXPECT_EQ(o.code, 2) << o.output;
  const std::string line = bad.string() + ": parameters[0].min: value 1 out of range [2, 60]";
  ASSERT_NE(o.output.find(line), std::string::npos) << o.output;
  EXPECT_EQ(o.output.find(line), o.output.rfind(line)) << "only rank 0 says it:\n" << o.output;

  // A spec that does not exist: rank 0 cannot read it, the others are told.
  const cli_test::Outcome missing = cli_test::shell(mpirun(2) + " tune " + (dir_ / "nope.json").string());
  EXPECT_EQ(missing.code, 2) << missing.output;
  EXPECT_NE(missing.output.find("nope.json"), std::string::npos) << missing.output;

  // A damaged journal on --resume: only rank 0 reads it; the workers are told to exit 2.
  const cli_test::Outcome first =
      cli_test::esplab("tune -q --no-plots " + spec_.string() + " --out " + (dir_ / "damaged").string());
  ASSERT_EQ(first.code, 0) << first.output;
  {
    std::ofstream j(dir_ / "damaged" / "evaluations.jsonl", std::ios::app);
    j << "{\"index\": oops}\n";
  }
  const cli_test::Outcome resumed = cli_test::shell(mpirun(2) + " tune --resume " + (dir_ / "damaged").string());
  EXPECT_EQ(resumed.code, 2) << resumed.output;
  EXPECT_NE(resumed.output.find("evaluations.jsonl: line "), std::string::npos) << resumed.output;
}

// Waits up to `seconds` for `done`, polling every 20 ms.
template <class F>
bool waitFor(F done, double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!done()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

TEST_F(CliTuneMpi, SigtermToMpirunLeavesAFolderResumeFinishesIntoTheSameResult) {
  // Longer stops (~0.1 s of work each) and a longer global stage, so the signal lands mid-tune:
  // mpirun passes SIGTERM on to the ranks only 1-2 s after it gets it.
  std::ofstream(spec_) << spec(100, 40);
  const cli_test::Outcome local =
      cli_test::esplab("tune -q --no-plots " + spec_.string() + " --out " + (dir_ / "local").string());
  ASSERT_EQ(local.code, 0) << local.output;
  const std::size_t full = journal(dir_ / "local").size();

  const fs::path out = dir_ / "killed", pid = dir_ / "pid", rc = dir_ / "rc";
  // Without `timeout`, so that $! is mpirun itself (a signal to timeout does not reach the ranks).
  const std::string cmd = kMpiEnv + " " + kMpiexec + " -np 2 --oversubscribe " + cli_test::binary() +
                          " tune -q --no-plots " + spec_.string() + " --out " + out.string();
  // In the background, with mpirun's pid (the process Ctrl-C reaches) and its exit code in files.
  ASSERT_EQ(std::system(("(" + cmd + " > " + (dir_ / "log").string() + " 2>&1 & echo $! > " + pid.string() +
                         "; wait $!; echo $? > " + rc.string() + ") &")
                            .c_str()),
            0);
  // Kill after the baseline and a first search evaluation, long before the 10th.
  ASSERT_TRUE(waitFor([&] { return fs::exists(out / "evaluations.jsonl") && journal(out).size() >= 2; }, 90))
      << cli_test::slurp(dir_ / "log");
  ASSERT_TRUE(waitFor([&] { return !cli_test::slurp(pid).empty(); }, 5));
  ::kill(std::stoi(cli_test::slurp(pid)), SIGTERM);
  ASSERT_TRUE(waitFor([&] { return !cli_test::slurp(rc).empty(); }, 60)) << "mpirun did not end after SIGTERM";
  const std::size_t kept = journal(out).size();
  EXPECT_LT(kept, full) << "the tune finished before the signal: nothing was interrupted";
  const auto status = nlohmann::json::parse(std::ifstream(out / "tune.json"))["status"];
  EXPECT_EQ(status, "interrupted") << "rank 0 did not write its folder on the signal";

  const cli_test::Outcome resumed = cli_test::shell(mpirun(2) + " tune -q --no-plots --resume " + out.string());
  ASSERT_EQ(resumed.code, 0) << resumed.output << cli_test::slurp(dir_ / "log");
  expectSameTune(dir_ / "local", out);
}

}  // namespace

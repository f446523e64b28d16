// The lap book (game/lap_book.cpp): a run stored is read back whole; best laps per mode and
// the gaps between modes.
#include "game/report/lap_book.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace game {
namespace {

namespace fs = std::filesystem;

fs::path tempDb(const std::string& name) {
  const fs::path d = fs::path(testing::TempDir()) / ("esplab_laps_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d / "sub" / "laps.sqlite";  // the folder is created on open
}

RunResult raceRun(const std::string& mode, std::vector<double> laps, double aggr = 1.08) {
  RunResult r;
  r.manoeuvre = "race";
  r.track = "race";
  r.mode = mode;
  r.driver = "path";
  r.aggressiveness = aggr;
  r.completed = true;
  r.laps_s = std::move(laps);
  for (size_t i = 0; i < r.laps_s.size(); ++i) r.sectors_s.push_back({r.laps_s[i] * 0.3, r.laps_s[i] * 0.7});
  r.time_s = 200;
  r.car_hash = "c0ffee";
  r.mode_hash = "beef" + mode;
  return r;
}

// A batch killed after storing a run and resumed stores it again with the same batch key: the
// book keeps the first row (same id) and adds nothing, laps included.
TEST(LapBook, BatchKeyStoresARunOnce) {
  LapBook book(tempDb("batch_key").string());
  const RunResult r = raceRun("race", {91.5});
  const int64_t first = book.record(r, "compare", "", "batch-1/race-race-a1.08");
  EXPECT_EQ(book.record(r, "compare", "", "batch-1/race-race-a1.08"), first);
  EXPECT_EQ(book.runCount(), 1);
  EXPECT_NE(book.record(r, "compare", "", "batch-2/race-race-a1.08"), first);  // another batch
  book.record(r, "run");  // no key: every record is a new row
  book.record(r, "run");
  EXPECT_EQ(book.runCount(), 4);
  EXPECT_EQ(book.run(first)->laps_s.size(), 1u);
}

TEST(LapBook, InsertAndReadBack) {
  const fs::path db = tempDb("roundtrip");
  {
    LapBook book(db.string());
    const int64_t id = book.record(raceRun("race", {91.5, 88.48}), "compare", "2024-05-01T12:00:00Z");
    const std::optional<StoredRun> s = book.run(id);
    ASSERT_TRUE(s.has_value());
    EXPECT_EQ(s->mode, "race");
    EXPECT_EQ(s->track, "race");
    EXPECT_EQ(s->driver, "path");
    EXPECT_DOUBLE_EQ(s->aggressiveness, 1.08);
    EXPECT_EQ(s->laps_s, (std::vector<double>{91.5, 88.48}));
    ASSERT_EQ(s->sectors_s.size(), 2u);
    EXPECT_DOUBLE_EQ(s->sectors_s[1][1], 88.48 * 0.7);
    EXPECT_EQ(s->car_hash, "c0ffee");
    EXPECT_EQ(s->mode_hash, "beefrace");
    EXPECT_EQ(s->esplab_version, ESPLAB_VERSION);
    EXPECT_EQ(s->recorded_at, "2024-05-01T12:00:00Z");
    EXPECT_EQ(s->source, "compare");
    EXPECT_TRUE(s->completed);
  }
  LapBook again(db.string());  // persisted, schema creation is idempotent
  EXPECT_EQ(again.runCount(), 1);
  EXPECT_FALSE(again.run(999).has_value());
}

TEST(LapBook, BestLapsPerModeWithGaps) {
  LapBook book(tempDb("best").string());
  book.record(raceRun("race", {90.0, 88.48}), "compare");
  book.record(raceRun("race", {89.0}, 0.95), "compare");
  book.record(raceRun("abs-tcs", {92.0, 90.012}), "compare");
  RunResult failed = raceRun("off", {80.0});
  failed.completed = false;
  failed.failure = "spun into the barrier";
  book.record(failed, "compare");  // stored, but its lap does not count as a best lap
  RunResult other = raceRun("race", {50.0});
  other.track = "skidpad";
  book.record(other, "play");
  EXPECT_EQ(book.runCount(), 5);

  const std::vector<BestLap> all = book.bestLaps({});
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[0].track, "race");
  EXPECT_EQ(all[0].mode, "race");
  EXPECT_DOUBLE_EQ(all[0].lap_s, 88.48);
  EXPECT_DOUBLE_EQ(all[0].aggressiveness, 1.08);  // the row of the best lap, not another one
  EXPECT_EQ(all[0].laps, 3);
  EXPECT_DOUBLE_EQ(all[0].gap_s, 0);
  EXPECT_EQ(all[1].mode, "abs-tcs");
  EXPECT_NEAR(all[1].gap_s, 90.012 - 88.48, 1e-9);
  EXPECT_NEAR(all[1].gap_pct, 100 * (90.012 - 88.48) / 88.48, 1e-9);
  EXPECT_EQ(all[2].track, "skidpad");
  EXPECT_DOUBLE_EQ(all[2].gap_s, 0);

  const std::vector<BestLap> only = book.bestLaps({"race", "abs-tcs"});
  ASSERT_EQ(only.size(), 1u);
  EXPECT_EQ(only[0].mode, "abs-tcs");
}

TEST(LapBook, HumanLapsStandBesideScriptedOnesWithTheirDevice) {
  const fs::path db = tempDb("human");
  LapBook book(db.string());
  book.record(raceRun("race", {91.0}), "run");
  RunResult human = raceRun("race", {95.5});
  human.driver = "human";
  human.device = "keyboard";
  const int64_t id = book.record(human, "play");
  EXPECT_EQ(book.run(id)->device, "keyboard");
  const auto best = book.bestLaps({});
  ASSERT_EQ(best.size(), 2u);  // one row per kind of driver in the same mode
  EXPECT_EQ(best[0].driver, "path");
  EXPECT_EQ(best[0].device, "");
  EXPECT_EQ(best[1].driver, "human");
  EXPECT_EQ(best[1].device, "keyboard");
  EXPECT_NEAR(best[1].gap_s, 4.5, 1e-9);
}

// A book written before the device column existed: the runs table as esplab created it then.
TEST(LapBook, AnOldBookWithoutTheDeviceColumnStillOpens) {
  const fs::path db = tempDb("old");
  fs::create_directories(db.parent_path());
  const std::string sql =
      "sqlite3 '" + db.string() + "' \"CREATE TABLE runs (id INTEGER PRIMARY KEY, recorded_at TEXT NOT NULL, "
      "esplab_version TEXT NOT NULL, manoeuvre TEXT NOT NULL, track TEXT NOT NULL, mode TEXT NOT NULL, "
      "driver TEXT NOT NULL, aggressiveness REAL NOT NULL, completed INTEGER NOT NULL, spun INTEGER NOT NULL, "
      "cones_hit INTEGER NOT NULL, time_s REAL NOT NULL, failure TEXT NOT NULL, car_hash TEXT NOT NULL, "
      "mode_hash TEXT NOT NULL, source TEXT NOT NULL); "
      "CREATE TABLE laps (run_id INTEGER NOT NULL REFERENCES runs(id) ON DELETE CASCADE, lap INTEGER NOT NULL, "
      "lap_s REAL NOT NULL, PRIMARY KEY (run_id, lap)); "
      "INSERT INTO runs VALUES (1, '2026-01-01T00:00:00Z', 'old', 'race', 'race', 'race', 'path', 1, 1, 0, 0, "
      "92, '', 'c', 'm', 'run'); INSERT INTO laps VALUES (1, 1, 92.0);\" 2>/dev/null";
  if (std::system(sql.c_str()) != 0) GTEST_SKIP() << "the sqlite3 shell is not installed";
  LapBook book(db.string());
  const auto best = book.bestLaps({});
  ASSERT_EQ(best.size(), 1u);
  EXPECT_DOUBLE_EQ(best[0].lap_s, 92.0);
  EXPECT_EQ(best[0].device, "");
  EXPECT_EQ(book.run(1)->device, "");
  RunResult human = raceRun("race", {99.0});
  human.driver = "human";
  human.device = "keyboard";
  EXPECT_EQ(book.run(book.record(human, "play"))->device, "keyboard");
}

TEST(LapBook, DefaultPathFollowsXdg) {
  const char* old = std::getenv("XDG_DATA_HOME");
  const std::string saved = old ? old : "";
  setenv("XDG_DATA_HOME", "/tmp/xdg-test", 1);
  EXPECT_EQ(defaultLapBookPath(), "/tmp/xdg-test/esplab/laps.sqlite");
  unsetenv("XDG_DATA_HOME");
  EXPECT_NE(defaultLapBookPath().find("/.local/share/esplab/laps.sqlite"), std::string::npos);
  if (old) setenv("XDG_DATA_HOME", saved.c_str(), 1);
}

// `esplab run --db FILE` prints this error and exits 2: it must name the lap book itself, also
// when its folder cannot be created (std::filesystem's message names only the folder).
TEST(LapBook, AnUnusablePathIsAnErrorNamingTheBook) {
  const fs::path dir = tempDb("unusable").parent_path().parent_path();
  fs::create_directories(dir);
  std::ofstream(dir / "plain") << "x";
  const std::string path = (dir / "plain" / "laps.sqlite").string();
  try {
    LapBook book(path);
    FAIL() << "opened " << path;
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(LapBook, FormatLapTime) {
  EXPECT_EQ(formatLapTime(88.48), "1:28.480");
  EXPECT_EQ(formatLapTime(90.012), "1:30.012");
  EXPECT_EQ(formatLapTime(5.0005), "0:05.001");
}

}  // namespace
}  // namespace game

// `esplab play` end to end under Xvfb: the window opens, frames are drawn (the screenshot is a
// picture, not a blank), scripted keys drive the car, and it exits 0 on the quit key and
// cleanly on SIGTERM. Skipped with a message when xvfb-run is missing; in CI (CI set) it fails.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <sys/wait.h>

#include <nlohmann/json.hpp>

#include "render/image_io.h"
#include "tests/input/evdev/samples.h"

namespace {

bool haveXvfb() { return std::system("command -v xvfb-run > /dev/null 2>&1") == 0; }

void requireXvfb() {
  if (haveXvfb()) return;
  const char* ci = std::getenv("CI");
  if (ci && *ci) GTEST_FAIL() << "CI: xvfb-run is missing (make deps installs xvfb and xauth)";
  GTEST_SKIP() << "xvfb-run not installed: the play smoke test needs an X server (in CI it fails)";
}

std::string dir() {
  const std::string d = ::testing::TempDir() + "esplab_play_smoke/";
  std::filesystem::create_directories(d);
  return d;
}

// Leak checking is off for the windowed child only: GLFW's teardown terminates the EGL display,
// Mesa then unloads its driver, and LeakSanitizer reports that driver's allocations from an
// "<unknown module>" no suppression can name (the headless renderer avoids it by never
// terminating its display). Play's own code is leak-checked in-process by the session,
// keyboard and scheduler tests; ASan and UBSan errors still fail this test.
const std::string kEsplab = "env ASAN_OPTIONS=detect_leaks=0 " + std::string(ESPLAB_BINARY_DIR) + "/esplab";
const std::string kXvfb = "xvfb-run -a -s '-screen 0 1280x720x24' ";

int exitCode(int status) { return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status); }

nlohmann::json readJson(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

TEST(PlaySmoke, DrivesOnScriptedKeysAndQuitsOnEsc) {
  requireXvfb();
  const std::string d = dir();
  {
    std::ofstream keys(d + "keys.txt");
    keys << "# full throttle from the flying start, a little steering, then Esc\n"
            "0.0 up down\n1.0 left down\n1.3 left up\n4.0 esc down\n";
  }
  std::filesystem::remove(d + "shot.png");
  const std::string cmd = kXvfb + kEsplab + " play --track race --mode normal --size 640x360 " +
                          "--no-lap-book --out " + d + " --script-keys " + d + "keys.txt --screenshot " + d +
                          "shot.png --stats-json " + d + "stats.json --duration 60 > " + d + "log.txt 2>&1";
  const int rc = exitCode(std::system(cmd.c_str()));
  std::ifstream log(d + "log.txt");
  const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  ASSERT_EQ(rc, 0) << text;
  const nlohmann::json s = readJson(d + "stats.json");
  EXPECT_EQ(s["exit_reason"], "quit key") << text;  // not the 60 s duration
  EXPECT_GT(s["frames_drawn"].get<int>(), 3);
  EXPECT_GT(s["ticks_run"].get<long long>(), 100);
  // The flying start is 60 km/h; with the throttle held the car is faster at the end.
  EXPECT_GT(s["speed_kmh"].get<double>(), 60.0) << s.dump();
  EXPECT_GT(s["distance_m"].get<double>(), 1.0);

  const render::Image img = render::readPng(d + "shot.png");
  EXPECT_EQ(img.width, 640);
  EXPECT_EQ(img.height, 360);
  std::set<uint32_t> colours;  // quantised to 4 bits a channel
  for (size_t i = 0; i + 3 < img.rgba.size(); i += 4)
    colours.insert(uint32_t(img.rgba[i] >> 4) << 8 | uint32_t(img.rgba[i + 1] >> 4) << 4 | (img.rgba[i + 2] >> 4));
  EXPECT_GT(colours.size(), 20u) << "the screenshot looks blank";
}

TEST(PlaySmoke, ExitsCleanlyOnSigterm) {
  requireXvfb();
  const std::string d = dir();
  // Start play, wait for its window, then SIGTERM it; the shell's exit code is play's.
  const std::string play = kEsplab + " play --track skidpad --size 320x180 --no-lap-book --out " + d +
                           " --stats-json " + d + "term.json --duration 120";
  const std::string script = "(" + play + " > " + d + "term.log 2>&1 & pid=$!; " +
                             "for i in $(seq 300); do grep -q GLFW " + d + "term.log && break; sleep 0.1; done; " +
                             "sleep 1; kill -TERM $pid; wait $pid)";
  const int rc = exitCode(std::system((kXvfb + "sh -c '" + script + "'").c_str()));
  std::ifstream log(d + "term.log");
  const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  ASSERT_EQ(rc, 0) << text;
  EXPECT_EQ(readJson(d + "term.json")["exit_reason"], "SIGTERM") << text;
}

// An evemu recording of a G29 played as the device (--device FILE.ev): the same mapping path
// as a live wheel. The throttle pedal (ABS_Z, 255 released, 0 floored) goes down at once and
// is released at 2.5 s; the keyboard's Esc still quits. --record-events writes what play
// applied, which must be a recording `esplab run --events` accepts.
TEST(PlaySmoke, DrivesFromARecordedWheelAndRecordsItsEvents) {
  requireXvfb();
  const std::string d = dir();
  {
    std::ofstream ev(d + "wheel.ev");
    ev << samples::kG29Description
       << "E: 1000.000000 0003 0000 32768\nE: 1000.000000 0003 0001 255\nE: 1000.000000 0003 0002 0\n"
          "E: 1000.000000 0003 0005 255\nE: 1000.000000 0000 0000 0000\n"
          "E: 1002.500000 0003 0002 255\nE: 1002.500000 0000 0000 0000\n";
    std::ofstream keys(d + "esc.txt");
    keys << "4.0 esc down\n";
  }
  std::filesystem::remove(d + "applied.ev");
  const std::string cmd = kXvfb + kEsplab + " play --track race --mode normal --size 320x180 --no-lap-book --out " +
                          d + " --device " + d + "wheel.ev --record-events " + d + "applied.ev --script-keys " + d +
                          "esc.txt --stats-json " + d + "wheel.json --duration 60 > " + d + "wheel.log 2>&1";
  const int rc = exitCode(std::system(cmd.c_str()));
  std::ifstream log(d + "wheel.log");
  const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  ASSERT_EQ(rc, 0) << text;
  EXPECT_NE(text.find("Logitech G29"), std::string::npos) << "the G29 preset was not chosen\n" << text;
  const nlohmann::json s = readJson(d + "wheel.json");
  EXPECT_EQ(s["exit_reason"], "quit key") << text;
  EXPECT_GT(s["max_speed_kmh"].get<double>(), 62.0) << "the recorded throttle did not drive: " << s.dump();
  ASSERT_TRUE(std::filesystem::exists(d + "applied.ev")) << text;
  const std::string replay = kEsplab + " run -m race --track race --mode normal --no-lap-book --events " + d +
                             "applied.ev --json " + d + "replay.json > " + d + "replay.log 2>&1";
  const int rrc = exitCode(std::system(replay.c_str()));
  EXPECT_NE(rrc, 2) << "esplab run --events refused play's recording";
  EXPECT_TRUE(std::filesystem::exists(d + "replay.json"));
}

}  // namespace

// `esplab capture`'s contract (README "Capture"): bad options name themselves and exit 2, so do a
// series manoeuvre and a missing EGL; a still is written and its JSON carries the run and the
// capture. Runs the built binary, as main_test.cpp does.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/game/cli/cli_runner.h"

namespace {

using cli_test::esplab;
using cli_test::Outcome;

std::filesystem::path tempDir(const std::string& name) { return cli_test::tempDir("capture_" + name); }

// The quick run: an ABS stop on μ 0.4 (7.7 s simulated, a fraction of a second of wall time).
const std::string kStop = "capture -m brake --mu 0.4 --size 320x180 --msaa 1 ";

void expectBadInput(const std::string& args, const std::string& names) {
  const Outcome o = esplab(args);
  EXPECT_EQ(o.code, 2) << args << "\n" << o.output;
  EXPECT_NE(o.output.find(names), std::string::npos) << args << "\n" << o.output;
}

TEST(CliCapture, BadOptionsExitTwoNamingTheOption) {
  const std::string out = " --out " + tempDir("bad").string();
  expectBadInput(kStop + "--size 320by180" + out, "--size");
  expectBadInput(kStop + "--size 8x8" + out, "--size");
  expectBadInput(kStop + "--camera fisheye" + out, "--camera");
  expectBadInput(kStop + "--fps 0" + out, "--fps");
  expectBadInput(kStop + "--from soon" + out, "--from");
  expectBadInput("capture -m brake --size 322x181 --video x.mp4" + out, "even");
  expectBadInput(kStop, "--out");  // nothing to write
}

TEST(CliCapture, ASeriesManoeuvreCannotBeCaptured) {
  expectBadInput("capture -m fmvss126 --out " + tempDir("series").string(), "cannot be captured");
}

TEST(CliCapture, NoEglDisplayExitsTwoWithTheRenderersMessage) {
  // glvnd finds no EGL vendor through an empty vendor list: no display on any platform.
  const auto dir = tempDir("noegl");
  const Outcome o = esplab(kStop + "--at 0.5s --out " + (dir / "x.png").string(),
                           "__EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent.json");
  EXPECT_EQ(o.code, 2) << o.output;
  EXPECT_NE(o.output.find("no EGL display"), std::string::npos) << o.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.png"));
}

TEST(CliCapture, AStillIsWrittenAndItsJsonCarriesRunAndCapture) {
  const auto png = tempDir("still") / "stop.png";
  const Outcome o = esplab(kStop + "--at 0.5s --out " + png.string() + " --json -", "", false);
  ASSERT_EQ(o.code, 0) << o.output;
  EXPECT_GT(std::filesystem::file_size(png), 1000u);
  const auto j = nlohmann::json::parse(o.output);
  EXPECT_EQ(j["frames_written"], 1);
  EXPECT_TRUE(j["video"].is_null());
  EXPECT_GT(j["render_fps"].get<double>(), 0);
  EXPECT_EQ(j["manoeuvre"], "brake");  // the run's own toJson fields are there too
}

TEST(CliCapture, AnUnwritableFrameFolderExitsTwoNamingIt) {
  // A folder below a regular file cannot be made, root included.
  const auto dir = tempDir("unwritable");
  {
    std::FILE* f = std::fopen((dir / "plain").c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fclose(f);
  }
  expectBadInput(kStop + "--to 0.5s --out " + (dir / "plain" / "frames").string(), "frame folder");
}

TEST(CliCapture, AStillPastTheRunsEndExitsTwo) {
  expectBadInput(kStop + "--at 60s --out " + (tempDir("late") / "x.png").string(), "past the run");
}

}  // namespace

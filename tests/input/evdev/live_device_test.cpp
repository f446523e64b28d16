// Discovery: game controllers among the event nodes, permission failures reported, not thrown.
#include "input/evdev/live_device.h"

#include <linux/input.h>

#include <cerrno>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

namespace ev = input::evdev;

TEST(LiveDevice, NoInputFolderIsAnEmptyList) {
  EXPECT_TRUE(ev::probeDevices("/nonexistent/esplab/input").empty());
}

TEST(LiveDevice, PermissionDeniedIsReportedPerNode) {
  const auto dir = std::filesystem::temp_directory_path() / ("esplab_evdev_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "event3") << "";
  std::ofstream(dir / "event10") << "";
  std::ofstream(dir / "mouse0") << "";  // not an event node: not probed
  // Root opens anything, so the failure is injected the way open(2) reports it.
  const auto denied = [](const char*, int) {
    errno = EACCES;
    return -1;
  };
  const std::vector<ev::DeviceProbe> probes = ev::probeDevices(dir.string(), denied);
  ASSERT_EQ(probes.size(), 2u);
  EXPECT_EQ(std::filesystem::path(probes[0].path).filename(), "event3");  // numeric order: 3 before 10
  EXPECT_EQ(probes[0].open_errno, EACCES);
  EXPECT_NE(ev::permissionHelp().find("input"), std::string::npos);
  try {
    ev::probeDevice((dir / "event3").string(), denied);
    ADD_FAILURE() << "no DeviceError";
  } catch (const ev::DeviceError& e) {
    EXPECT_TRUE(e.permissionDenied());
  }
  std::filesystem::remove_all(dir);
}

TEST(LiveDevice, GameControllersAreTellApartFromTouchpads) {
  ev::DeviceInfo wheel;
  wheel.axes = {{ABS_X, 0, 65535, 0, 0, 0}};
  wheel.keys = {BTN_TRIGGER};
  EXPECT_TRUE(ev::isGameController(wheel));
  ev::DeviceInfo touchpad = wheel;
  touchpad.keys = {BTN_LEFT, BTN_TOOL_FINGER, BTN_TOUCH};
  EXPECT_FALSE(ev::isGameController(touchpad));
  ev::DeviceInfo keyboard;
  keyboard.keys = {KEY_A};
  EXPECT_FALSE(ev::isGameController(keyboard));
}

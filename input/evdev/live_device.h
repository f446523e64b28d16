#pragma once
// Live evdev devices through libevdev: discovery of joysticks, wheels and pedals among
// /dev/input/event*, and an EventSource that survives the device being unplugged and plugged
// in again (hot-plug: the same name and ids reappearing, on any event node).
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "input/evdev/device_info.h"
#include "input/evdev/force_feedback.h"
#include "input/evdev/mapper.h"
#include "input/evdev/mapping.h"

struct libevdev;  // libevdev/libevdev.h, kept out of this header

namespace input::evdev {

// A device node that could not be opened or read.
class DeviceError : public std::runtime_error {
 public:
  DeviceError(const std::string& path, int err, const std::string& what);
  int error() const { return err_; }  // errno
  bool permissionDenied() const;

 private:
  int err_;
};

// What to tell a person whose devices cannot be opened for lack of permission.
std::string permissionHelp();

struct DeviceProbe {
  std::string path;
  int open_errno = 0;          // 0: opened and read
  DeviceInfo info;             // valid when open_errno == 0
  bool is_game_controller = false;  // a joystick, wheel, pedal set or pad (not a keyboard, mouse, touchpad)
};

// Opens a node the way ::open does (tests inject failures).
using OpenFunction = std::function<int(const char* path, int flags)>;

// Every /dev/input/event* (numeric order), opened read-only and described. Nodes that cannot be
// opened are listed with their errno; nothing throws.
std::vector<DeviceProbe> probeDevices(const std::string& dir = "/dev/input", const OpenFunction& open_fn = {});
// Reads one node. Throws DeviceError.
DeviceProbe probeDevice(const std::string& path, const OpenFunction& open_fn = {});
// Whether a described device is a game controller: absolute axes and joystick/gamepad buttons
// or wheel/pedal axes, and no touch or pen tool (touchpads and tablets have ABS_X too).
bool isGameController(const DeviceInfo& d);

// A live device. Opened read-write when allowed (force feedback writes to it), else read-only.
// When a read reports the device gone (ENODEV), it closes it and reports Disconnected; every
// `rescan_interval_ticks` it looks for the same device among `dir`'s nodes and reopens it,
// first replaying the device's current axis and button state as events (the first poll after
// the first open does the same, so a pedal already pressed at the start is seen).
class LiveSource : public EventSource {
 public:
  // Throws DeviceError (permissionDenied() for EACCES/EPERM).
  explicit LiveSource(const std::string& path, std::string dir = "/dev/input", long long rescan_interval_ticks = 500);
  ~LiveSource() override;
  LiveSource(const LiveSource&) = delete;
  LiveSource& operator=(const LiveSource&) = delete;

  const DeviceInfo& info() const override { return info_; }
  Status poll(long long tick, std::vector<InputEvent>& out) override;
  int fd() const { return fd_; }  // -1 while disconnected
  bool writable() const { return writable_; }

 private:
  // Opens `path` and queues its current state in pending_; when `must_match`, only the device
  // described by info_ is accepted (hot-plug).
  bool open(const std::string& path, bool must_match);
  void close();

  DeviceInfo info_;
  std::string dir_;
  long long rescan_interval_ticks_;
  long long last_scan_tick_ = -1;
  int fd_ = -1;
  bool writable_ = false;
  std::vector<InputEvent> pending_;  // the state read at open, handed out by the next poll
  ::libevdev* dev_ = nullptr;
};

// The force-feedback device for a live source, or nullptr when the profile leaves force
// feedback off (every pad preset does), the node is read-only, or the device has none of the
// constant, spring and rumble effects. The source must outlive it.
std::unique_ptr<ForceFeedbackDevice> openForceFeedback(const LiveSource& source, const MappingProfile& profile);

}  // namespace input::evdev

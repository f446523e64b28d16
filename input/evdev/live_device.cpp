#include "input/evdev/live_device.h"

#include <fcntl.h>
#include <libevdev/libevdev.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>

namespace input::evdev {

namespace {

int openNode(const OpenFunction& fn, const char* path, int flags) {
  return fn ? fn(path, flags) : ::open(path, flags);
}

DeviceInfo describe(libevdev* dev, const std::string& path) {
  DeviceInfo d;
  d.path = path;
  const char* name = libevdev_get_name(dev);
  d.name = name ? name : "";
  d.bustype = libevdev_get_id_bustype(dev);
  d.vendor = libevdev_get_id_vendor(dev);
  d.product = libevdev_get_id_product(dev);
  d.version = libevdev_get_id_version(dev);
  if (libevdev_has_event_type(dev, EV_ABS))
    for (int c = 0; c <= ABS_MAX; ++c)
      if (libevdev_has_event_code(dev, EV_ABS, unsigned(c))) {
        const input_absinfo* ai = libevdev_get_abs_info(dev, unsigned(c));
        if (!ai) continue;
        d.axes.push_back({c, ai->minimum, ai->maximum, ai->fuzz, ai->flat, ai->resolution});
      }
  if (libevdev_has_event_type(dev, EV_KEY))
    for (int c = 0; c <= KEY_MAX; ++c)
      if (libevdev_has_event_code(dev, EV_KEY, unsigned(c))) d.keys.push_back(c);
  if (libevdev_has_event_type(dev, EV_FF))
    for (int c = 0; c <= FF_MAX; ++c)
      if (libevdev_has_event_code(dev, EV_FF, unsigned(c))) d.ff_effects.push_back(c);
  return d;
}

int nodeNumber(const std::string& path) {
  const std::string f = std::filesystem::path(path).filename().string();
  try {
    return std::stoi(f.substr(5));
  } catch (...) {
    return 1 << 30;
  }
}

}  // namespace

DeviceError::DeviceError(const std::string& path, int err, const std::string& what)
    : std::runtime_error(path + ": " + what + " (" + std::strerror(err) + ")"), err_(err) {}

bool DeviceError::permissionDenied() const { return err_ == EACCES || err_ == EPERM; }

std::string permissionHelp() {
  return "The input device nodes (/dev/input/event*) belong to root and the 'input' group. Either add "
         "yourself to that group (sudo usermod -aG input $USER, then log out and in again), or give "
         "the logged-in user game controllers with a udev rule, e.g. in "
         "/etc/udev/rules.d/70-esplab-joystick.rules:\n"
         "  SUBSYSTEM==\"input\", KERNEL==\"event*\", ENV{ID_INPUT_JOYSTICK}==\"1\", TAG+=\"uaccess\"\n"
         "then: sudo udevadm control --reload && sudo udevadm trigger";
}

bool isGameController(const DeviceInfo& d) {
  if (d.axes.empty()) return false;
  for (int k : {BTN_TOUCH, BTN_TOOL_FINGER, BTN_TOOL_PEN, BTN_STYLUS})
    if (d.hasKey(k)) return false;
  for (int a : {ABS_WHEEL, ABS_GAS, ABS_BRAKE, ABS_THROTTLE, ABS_RUDDER})
    if (d.axis(a)) return true;
  for (int k : d.keys)
    if ((k >= BTN_JOYSTICK && k < BTN_DIGI) || (k >= BTN_TRIGGER_HAPPY && k <= BTN_TRIGGER_HAPPY40)) return true;
  return false;
}

DeviceProbe probeDevice(const std::string& path, const OpenFunction& open_fn) {
  const int fd = openNode(open_fn, path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw DeviceError(path, errno, "cannot open");
  libevdev* dev = nullptr;
  const int rc = libevdev_new_from_fd(fd, &dev);
  if (rc < 0) {
    ::close(fd);
    throw DeviceError(path, -rc, "not an evdev device");
  }
  DeviceProbe p;
  p.path = path;
  p.info = describe(dev, path);
  p.is_game_controller = isGameController(p.info);
  libevdev_free(dev);
  ::close(fd);
  return p;
}

std::vector<DeviceProbe> probeDevices(const std::string& dir, const OpenFunction& open_fn) {
  std::vector<std::string> nodes;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("event", 0) == 0) nodes.push_back(e.path().string());
  }
  std::sort(nodes.begin(), nodes.end(), [](const std::string& a, const std::string& b) { return nodeNumber(a) < nodeNumber(b); });
  std::vector<DeviceProbe> out;
  for (const std::string& n : nodes) {
    try {
      out.push_back(probeDevice(n, open_fn));
    } catch (const DeviceError& e) {
      DeviceProbe p;
      p.path = n;
      p.open_errno = e.error();
      out.push_back(p);
    }
  }
  return out;
}

LiveSource::LiveSource(const std::string& path, std::string dir, long long rescan_interval_ticks)
    : dir_(std::move(dir)), rescan_interval_ticks_(rescan_interval_ticks) {
  if (!open(path, false)) throw DeviceError(path, errno, "cannot open");
}

LiveSource::~LiveSource() { close(); }

bool LiveSource::open(const std::string& path, bool must_match) {
  int fd = ::open(path.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
  writable_ = fd >= 0;
  if (fd < 0) fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return false;
  libevdev* dev = nullptr;
  const int rc = libevdev_new_from_fd(fd, &dev);
  if (rc < 0) {
    ::close(fd);
    errno = -rc;
    return false;
  }
  DeviceInfo d = describe(dev, path);
  if (must_match && !d.sameDevice(info_)) {
    libevdev_free(dev);
    ::close(fd);
    return false;
  }
  fd_ = fd;
  dev_ = dev;
  info_ = std::move(d);
  // The device as it is now: its axes where they stand, its buttons as held.
  pending_.clear();
  for (const AxisInfo& a : info_.axes)
    pending_.push_back({0, EV_ABS, uint16_t(a.code), libevdev_get_event_value(dev_, EV_ABS, unsigned(a.code))});
  for (int k : info_.keys)
    if (libevdev_get_event_value(dev_, EV_KEY, unsigned(k))) pending_.push_back({0, EV_KEY, uint16_t(k), 1});
  return true;
}

void LiveSource::close() {
  if (dev_) libevdev_free(dev_);
  if (fd_ >= 0) ::close(fd_);
  dev_ = nullptr;
  fd_ = -1;
}

EventSource::Status LiveSource::poll(long long tick, std::vector<InputEvent>& out) {
  if (!dev_) {
    if (last_scan_tick_ >= 0 && tick - last_scan_tick_ < rescan_interval_ticks_) return Status::Disconnected;
    last_scan_tick_ = tick;
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(dir_, ec)) {
      if (e.path().filename().string().rfind("event", 0) != 0) continue;
      if (open(e.path().string(), true)) break;
    }
    if (!dev_) return Status::Disconnected;
  }
  out.insert(out.end(), pending_.begin(), pending_.end());
  pending_.clear();
  input_event ev;
  unsigned flags = LIBEVDEV_READ_FLAG_NORMAL;
  for (;;) {
    const int rc = libevdev_next_event(dev_, flags, &ev);
    if (rc == -EAGAIN) {
      if (flags == LIBEVDEV_READ_FLAG_SYNC) {  // resynchronised; back to normal reading
        flags = LIBEVDEV_READ_FLAG_NORMAL;
        continue;
      }
      break;
    }
    if (rc == LIBEVDEV_READ_STATUS_SYNC) {
      // Events were dropped (SYN_DROPPED): libevdev hands out the delta to the true state.
      flags = LIBEVDEV_READ_FLAG_SYNC;
      out.push_back({int64_t(ev.input_event_sec) * 1'000'000 + ev.input_event_usec, ev.type, ev.code, ev.value});
      continue;
    }
    if (rc < 0) {  // -ENODEV: unplugged
      close();
      last_scan_tick_ = tick;
      return Status::Disconnected;
    }
    out.push_back({int64_t(ev.input_event_sec) * 1'000'000 + ev.input_event_usec, ev.type, ev.code, ev.value});
  }
  return Status::Connected;
}

std::unique_ptr<ForceFeedbackDevice> openForceFeedback(const LiveSource& source, const MappingProfile& profile) {
  const DeviceInfo& d = source.info();
  const bool constant = d.hasFf(FF_CONSTANT), spring = d.hasFf(FF_SPRING), rumble = d.hasFf(FF_RUMBLE);
  if (!profile.force_feedback || !source.writable() || source.fd() < 0 || !(constant || spring || rumble)) return nullptr;
  return std::make_unique<EvdevForceFeedback>(source.fd(), constant, spring, rumble);
}

}  // namespace input::evdev

#include "game/play/device_source.h"

#include <filesystem>
#include <ostream>
#include <stdexcept>

#include "input/evdev/evemu.h"
#include "input/evdev/live_device.h"
#include "input/evdev/mapping.h"

namespace game::play {

namespace ev = input::evdev;

RecordingEventSource::RecordingEventSource(std::unique_ptr<ev::EventSource> inner, std::ostream& out)
    : inner_(std::move(inner)), writer_(out, inner_->info()) {
  writer_.begin(0);  // tick 0 of the recording is tick 0 of the session
}

ev::EventSource::Status RecordingEventSource::poll(long long tick, std::vector<ev::InputEvent>& out) {
  if (tick < last_tick_) offset_ += last_tick_ + 1;  // a restart: the session's clock goes on
  last_tick_ = tick;
  batch_.clear();
  const Status status = inner_->poll(tick, batch_);
  for (ev::InputEvent e : batch_) {
    out.push_back(e);
    e.time_us = (offset_ + tick) * 1000;  // applied on this tick: a replay releases it here
    writer_.write(e);
  }
  return status;
}

DeviceSource::DeviceSource(std::unique_ptr<ev::EventSource> source, ev::MappingProfile profile,
                           const ev::DeviceInputSettings& settings, std::function<int()> gearbox_gear)
    : input_(std::move(source), std::move(profile), settings),
      gearbox_gear_(std::move(gearbox_gear)),
      name_(input_.mapper().device().name.empty() ? "device" : input_.mapper().device().name) {}

input::ControlFrame DeviceSource::sample(long long tick, double speed_mps) {
  return input_.tick(tick, speed_mps, gearbox_gear_ ? gearbox_gear_() : 1);
}

std::optional<ev::ForceFeedbackLevels> DeviceSource::feel(const ev::ForceFeedbackInputs& in) {
  const ev::MappingProfile& p = profile();
  ev::ForceFeedbackDevice* device = fixed_ffb_;
  if (!device && live_) {
    if (live_->fd() != live_ffb_fd_) {
      if (live_ffb_) live_ffb_->deviceLost();  // unplugged (and maybe back on a new descriptor)
      live_ffb_.reset();
      live_ffb_fd_ = live_->fd();
      if (live_ffb_fd_ >= 0) live_ffb_ = ev::openForceFeedback(*live_, p);
    }
    device = live_ffb_.get();
  }
  if (!device || !p.force_feedback) return std::nullopt;
  ev::ForceFeedbackSettings settings;
  settings.gain = p.force_feedback_gain;
  const ev::ForceFeedbackLevels levels = ev::forceFeedback(in, settings);
  device->upload(levels);
  return levels;
}

std::unique_ptr<DeviceSource> openDeviceSource(const DeviceChoice& choice, std::function<int()> gearbox_gear,
                                               std::string& note) {
  namespace fs = std::filesystem;
  std::unique_ptr<ev::EventSource> source;
  std::string path = choice.device;
  if (path == "auto") {
    bool denied = false;
    for (const ev::DeviceProbe& p : ev::probeDevices()) {
      if (p.open_errno != 0) {
        denied = denied || p.open_errno == EACCES || p.open_errno == EPERM;
        continue;
      }
      if (ev::isGameController(p.info)) {
        path = p.path;
        break;
      }
    }
    if (path == "auto") {
      if (denied)
        throw std::invalid_argument("--device auto: some input devices cannot be opened. " +
                                    ev::permissionHelp());
      note = "no game controller found: driving with the keyboard";
      return nullptr;
    }
  }
  std::error_code ec;
  const ev::LiveSource* live = nullptr;
  if (fs::is_regular_file(path, ec)) {
    // An evemu recording played as the device: events released by tick, as `run --events` does.
    source = std::make_unique<ev::RecordedSource>(ev::readEvemu(path));
  } else {
    try {
      auto l = std::make_unique<ev::LiveSource>(path);
      live = l.get();
      source = std::move(l);
    } catch (const ev::DeviceError& e) {
      throw std::invalid_argument(std::string("--device ") + e.what() +
                                  (e.permissionDenied() ? ". " + ev::permissionHelp() : ""));
    }
  }
  ev::MappingProfile profile;
  if (!choice.mapping.empty()) {
    profile = ev::loadProfile(choice.mapping);
  } else {
    const std::vector<ev::MappingProfile> presets = ev::loadPresets();
    const ev::MappingProfile* p = ev::choosePreset(presets, source->info());
    if (!p) throw std::invalid_argument("--device " + path + ": no mapping preset fits it; pass --mapping");
    profile = *p;
  }
  note = "device " + path + " (" + source->info().name + "), mapping " +
         (profile.file.empty() ? profile.name : profile.file);
  if (choice.record) source = std::make_unique<RecordingEventSource>(std::move(source), *choice.record);
  ev::DeviceInputSettings settings;
  settings.mapper.max_steer_wheel_rad = choice.max_steer_wheel_rad;
  auto device = std::make_unique<DeviceSource>(std::move(source), std::move(profile), settings, std::move(gearbox_gear));
  device->setLiveDevice(live);
  return device;
}

}  // namespace game::play

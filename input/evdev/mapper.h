#pragma once
// From evdev events to a ControlFrame, through a mapping profile: the one path for a live
// device and for a recording (`esplab run --events`), so a recording tests what a person drives.
//
//   EventSource (live libevdev device | recording | test fake)
//     → Mapper (profile: axes normalised with the device's range, dead zones, curves, buttons)
//     → GearShifter (shift actions, H-pattern) → ControlFrame
//
// DeviceInput ties them together and handles hot-plug: while the source reports the device
// gone, the frame is input::safeNeutral with device_connected = false.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "input/controls.h"
#include "input/evdev/device_info.h"
#include "input/evdev/evemu.h"
#include "input/evdev/mapping.h"
#include "input/gear_shifter.h"

namespace input::evdev {

struct MapperSettings {
  double max_steer_wheel_rad = 7.34;  // the car's steering-wheel angle at full road-wheel lock [rad]
                                      // (997: ratio 14.5 × 29° = 420.5° = 7.34 rad)
};

class Mapper {
 public:
  // Bindings to axes or buttons the device lacks are dropped with a warning (a generic profile
  // on an odd device still maps what it can).
  Mapper(MappingProfile profile, DeviceInfo device, const MapperSettings& s = {});
  Mapper(const Mapper&) = delete;  // holds pointers into its own device description
  Mapper& operator=(const Mapper&) = delete;

  void handle(const InputEvent& e);
  // Every control back to rest (centred, released, no button held): the device went away, and
  // what it held then must not come back stale.
  void reset();
  // The controls now (speed for a stick's speed-sensitive steering [m/s]) and the action edges
  // since the last call, which are then cleared. Gear fields are left at their defaults.
  ControlFrame take(double speed_mps);
  // The H-pattern gate held now (0 = none), or nullopt when the profile has no H-pattern.
  std::optional<int> hPatternGear() const;

  const std::vector<std::string>& warnings() const { return warnings_; }
  const MappingProfile& profile() const { return profile_; }
  const DeviceInfo& device() const { return device_; }

 private:
  double steer(double speed_mps) const;
  double pedal(const PedalBinding& b, const AxisInfo* a) const;
  int value(const AxisInfo* a, int rest) const;
  bool seen(const AxisInfo* a) const;
  int restValue(const AxisInfo& a, bool rests_at_max) const;

  MappingProfile profile_;
  DeviceInfo device_;
  MapperSettings s_;
  const AxisInfo* steer_axis_ = nullptr;
  const AxisInfo *throttle_axis_ = nullptr, *brake_axis_ = nullptr, *clutch_axis_ = nullptr,
                 *combined_axis_ = nullptr;
  std::vector<std::pair<int, int>> axis_values_;  // (code, raw value) seen so far
  std::vector<int> keys_down_;                    // EV_KEY codes held now
  uint32_t pending_actions_ = 0;
  std::vector<std::string> warnings_;
};

// A device's event stream: live or recorded.
class EventSource {
 public:
  enum class Status { Connected, Disconnected };
  virtual ~EventSource() = default;
  virtual const DeviceInfo& info() const = 0;
  // Appends the events due by `tick` (a recording: those at tick ≤ `tick`; a live device: all
  // that arrived) and says whether the device is there.
  virtual Status poll(long long tick, std::vector<InputEvent>& out) = 0;
};

// A recording released by tick: the event at time t (from the first event) applies from tick
// floor(t · 1000 / s). Never disconnects.
class RecordedSource : public EventSource {
 public:
  explicit RecordedSource(Recording r) : rec_(std::move(r)) {}
  const DeviceInfo& info() const override { return rec_.device; }
  Status poll(long long tick, std::vector<InputEvent>& out) override;
  const Recording& recording() const { return rec_; }

 private:
  Recording rec_;
  size_t next_ = 0;
};

struct DeviceInputSettings {
  MapperSettings mapper;
  GearShifterSettings gears;
};

class DeviceInput {
 public:
  DeviceInput(std::unique_ptr<EventSource> source, MappingProfile profile, const DeviceInputSettings& s = {});
  // One simulation tick: polls the source, maps its events and returns the frame.
  // `gearbox_gear`: the car's current gear (see GearShifter::update).
  ControlFrame tick(long long tick, double speed_mps, int gearbox_gear);

  const Mapper& mapper() const { return mapper_; }
  EventSource& source() { return *source_; }

 private:
  std::unique_ptr<EventSource> source_;
  Mapper mapper_;
  GearShifter shifter_;
  DriverCommand last_;
  bool connected_ = true;
  std::vector<InputEvent> events_;
};

}  // namespace input::evdev

#include "input/evdev/mapper.h"

#include <linux/input.h>

#include <algorithm>
#include <cmath>

#include "common/units.h"
#include "input/evdev/axis.h"
#include "input/evdev/codes.h"

namespace input::evdev {

Mapper::Mapper(MappingProfile profile, DeviceInfo device, const MapperSettings& s)
    : profile_(std::move(profile)), device_(std::move(device)), s_(s) {
  auto bind = [this](int code, const char* what) -> const AxisInfo* {
    if (code < 0) return nullptr;
    const AxisInfo* a = device_.axis(code);
    if (!a) warnings_.push_back(std::string(what) + ": the device has no axis " + codeName(EV_ABS, code) + "; not mapped");
    return a;
  };
  steer_axis_ = bind(profile_.steering.axis, "steering");
  throttle_axis_ = bind(profile_.throttle.axis, "throttle");
  brake_axis_ = bind(profile_.brake.axis, "brake");
  clutch_axis_ = bind(profile_.clutch.axis, "clutch");
  combined_axis_ = bind(profile_.combined.axis, "combined_pedals");
  // A recording's description may lack the key bits (hand-written files); only warn when the
  // device lists keys at all and this one is missing.
  if (!device_.keys.empty()) {
    for (const ActionInfo& a : actionList())
      for (int code : profile_.buttons[size_t(a.action)])
        if (!device_.hasKey(code))
          warnings_.push_back(std::string(a.name) + ": the device has no button " + codeName(EV_KEY, code));
  }
}

void Mapper::reset() {
  axis_values_.clear();
  keys_down_.clear();
  pending_actions_ = 0;
}

void Mapper::handle(const InputEvent& e) {
  if (e.type == EV_ABS) {
    for (auto& [code, v] : axis_values_)
      if (code == e.code) {
        v = e.value;
        return;
      }
    axis_values_.emplace_back(e.code, e.value);
  } else if (e.type == EV_KEY) {
    const auto it = std::find(keys_down_.begin(), keys_down_.end(), int(e.code));
    if (e.value == 0) {
      if (it != keys_down_.end()) keys_down_.erase(it);
      return;
    }
    if (e.value != 1 || it != keys_down_.end()) return;  // 2 = autorepeat, or already held: no edge
    keys_down_.push_back(e.code);
    for (const ActionInfo& a : actionList()) {
      const std::vector<int>& codes = profile_.buttons[size_t(a.action)];
      if (std::find(codes.begin(), codes.end(), int(e.code)) != codes.end())
        pending_actions_ |= 1u << unsigned(a.action);
    }
  }
}

int Mapper::value(const AxisInfo* a, int rest) const {
  for (const auto& [code, v] : axis_values_)
    if (code == a->code) return v;
  return rest;  // not moved since the start (or since reconnecting): at rest
}

bool Mapper::seen(const AxisInfo* a) const {
  for (const auto& [code, v] : axis_values_)
    if (code == a->code) return true;
  return false;
}

int Mapper::restValue(const AxisInfo& a, bool rests_at_max) const { return rests_at_max ? a.maximum : a.minimum; }

double Mapper::pedal(const PedalBinding& b, const AxisInfo* a) const {
  if (!a) return 0;
  return applyDeadzone(pedalAxis(value(a, restValue(*a, b.rests_at_max)), *a, b.rests_at_max), b.deadzone);
}

double Mapper::steer(double speed_mps) const {
  if (!steer_axis_ || !seen(steer_axis_)) return 0;  // not moved yet: centred
  const SteeringBinding& b = profile_.steering;
  const AxisInfo& a = *steer_axis_;
  // evdev wheels and sticks read their minimum at full left; ISO 8855 steering is + left.
  double left = -centredAxis(value(&a, (a.minimum + a.maximum) / 2), a);
  if (b.invert) left = -left;
  left = applyDeadzone(left, b.deadzone);
  const double max = s_.max_steer_wheel_rad;
  if (b.wheel_range_deg > 0) {
    // A real wheel: its angle is the car's steering-wheel angle, up to the car's own lock.
    const double angle = left * units::degToRad(0.5 * b.wheel_range_deg);
    return std::clamp(angle, -max, max);
  }
  // A stick: a share of the car's lock, less at speed (a thumb cannot be as fine as hands).
  double share = 1;
  if (b.halving_speed_kmh > 0)
    share = std::max(b.min_share, 1 / (1 + units::mpsToKmh(std::max(speed_mps, 0.0)) / b.halving_speed_kmh));
  return responseCurve(left, b.curve_exponent) * share * max;
}

std::optional<int> Mapper::hPatternGear() const {
  if (!profile_.hasHPattern()) return std::nullopt;
  for (int g = 0; g < kHPatternGates; ++g) {
    const int code = profile_.h_pattern[size_t(g)];
    if (code >= 0 && std::find(keys_down_.begin(), keys_down_.end(), code) != keys_down_.end())
      return g == 0 ? -1 : g;
  }
  return 0;
}

ControlFrame Mapper::take(double speed_mps) {
  ControlFrame f;
  f.command.steer_wheel_rad = steer(speed_mps);
  f.command.throttle = pedal(profile_.throttle, throttle_axis_);
  f.command.brake = pedal(profile_.brake, brake_axis_);
  f.command.clutch = pedal(profile_.clutch, clutch_axis_);
  if (combined_axis_ && seen(combined_axis_)) {
    const AxisInfo& a = *combined_axis_;
    double x = applyDeadzone(centredAxis(value(&a, (a.minimum + a.maximum) / 2), a), profile_.combined.deadzone);
    if (profile_.combined.throttle_at_min) x = -x;  // x > 0: towards the throttle
    f.command.throttle = std::max(x, 0.0);
    f.command.brake = std::max(-x, 0.0);
  }
  f.actions = pending_actions_;
  pending_actions_ = 0;
  return f;
}

EventSource::Status RecordedSource::poll(long long tick, std::vector<InputEvent>& out) {
  while (next_ < rec_.events.size() && eventTick(rec_.events[next_].time_us) <= tick) out.push_back(rec_.events[next_++]);
  return Status::Connected;
}

DeviceInput::DeviceInput(std::unique_ptr<EventSource> source, MappingProfile profile, const DeviceInputSettings& s)
    : source_(std::move(source)), mapper_(std::move(profile), source_->info(), s.mapper), shifter_(s.gears) {
  shifter_.apply(last_);
}

ControlFrame DeviceInput::tick(long long tick, double speed_mps, int gearbox_gear) {
  events_.clear();
  const bool connected = source_->poll(tick, events_) == EventSource::Status::Connected;
  ControlFrame f;
  if (!connected) {
    if (connected_) mapper_.reset();
    connected_ = false;
    f.command = safeNeutral(last_);
    f.device_connected = false;
    shifter_.apply(f.command);
    last_ = f.command;
    return f;
  }
  connected_ = true;
  for (const InputEvent& e : events_) mapper_.handle(e);
  f = mapper_.take(speed_mps);
  shifter_.update(f.actions, mapper_.hPatternGear(), gearbox_gear);
  shifter_.apply(f.command);
  last_ = f.command;
  return f;
}

}  // namespace input::evdev

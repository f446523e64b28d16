#include "input/evdev/force_feedback.h"

#include <linux/input.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace input::evdev {

ForceFeedbackLevels forceFeedback(const ForceFeedbackInputs& in, const ForceFeedbackSettings& s) {
  ForceFeedbackLevels l;
  const double gain = std::clamp(s.gain, 0.0, 1.0);
  if (s.full_scale_torque_nm > 0 && std::isfinite(in.aligning_torque_nm))
    l.constant = gain * std::clamp(in.aligning_torque_nm / s.full_scale_torque_nm, -1.0, 1.0);
  const double v = std::isfinite(in.speed_mps) ? std::abs(in.speed_mps) : 0;
  if (s.standstill_speed_mps > 0 && v < s.standstill_speed_mps)
    l.spring = gain * s.standstill_spring * (1 - v / s.standstill_speed_mps);
  if (in.kerb_contact) l.rumble_strong = gain * s.kerb_rumble;
  if (in.abs_active) l.rumble_weak = gain * s.abs_rumble;
  return l;
}

EvdevForceFeedback::EvdevForceFeedback(int fd, bool has_constant, bool has_spring, bool has_rumble)
    : fd_(fd), has_constant_(has_constant), has_spring_(has_spring), has_rumble_(has_rumble) {}

EvdevForceFeedback::~EvdevForceFeedback() {
  if (fd_ < 0) return;
  for (int id : {constant_id_, spring_id_, rumble_id_})
    if (id >= 0) ioctl(fd_, EVIOCRMFF, id);
}

void EvdevForceFeedback::deviceLost() {
  fd_ = -1;
  constant_id_ = spring_id_ = rumble_id_ = -1;
}

bool EvdevForceFeedback::send(int& id, void* effect_ptr) {
  auto* effect = static_cast<ff_effect*>(effect_ptr);
  effect->id = short(id);  // -1: a new effect; the kernel gives it an id
  if (ioctl(fd_, EVIOCSFF, effect) < 0) return false;
  if (id < 0) {
    id = effect->id;
    input_event play{};
    play.type = EV_FF;
    play.code = uint16_t(id);
    play.value = 1;  // play once, with the effect's infinite length: an update changes it in place
    if (write(fd_, &play, sizeof play) != ssize_t(sizeof play)) return false;
  }
  return true;
}

bool EvdevForceFeedback::upload(const ForceFeedbackLevels& l) {
  if (fd_ < 0) return false;
  bool ok = true;
  if (has_constant_) {
    ff_effect e{};
    e.type = FF_CONSTANT;
    e.direction = 0x4000;  // the kernel's 90°: a positive level pushes left
    e.u.constant.level = int16_t(std::lround(std::clamp(l.constant, -1.0, 1.0) * 32767));
    ok = send(constant_id_, &e) && ok;
  }
  if (has_spring_) {
    ff_effect e{};
    e.type = FF_SPRING;
    const auto k = int16_t(std::lround(std::clamp(l.spring, 0.0, 1.0) * 32767));
    e.u.condition[0].right_coeff = e.u.condition[0].left_coeff = k;
    e.u.condition[0].right_saturation = e.u.condition[0].left_saturation = 0xffff;
    ok = send(spring_id_, &e) && ok;
  }
  if (has_rumble_) {
    ff_effect e{};
    e.type = FF_RUMBLE;
    e.u.rumble.strong_magnitude = uint16_t(std::lround(std::clamp(l.rumble_strong, 0.0, 1.0) * 0xffff));
    e.u.rumble.weak_magnitude = uint16_t(std::lround(std::clamp(l.rumble_weak, 0.0, 1.0) * 0xffff));
    ok = send(rumble_id_, &e) && ok;
  }
  return ok;
}

}  // namespace input::evdev

#include "input/gear_shifter.h"

#include <algorithm>

namespace input {

GearShifter::GearShifter(const GearShifterSettings& s)
    : s_(s), gear_(std::clamp(s.initial_gear, -1, s.max_gear)), auto_(s.initial_auto) {}

void GearShifter::update(uint32_t actions, std::optional<int> h_pattern_gear, int gearbox_gear) {
  auto has = [actions](Action a) { return (actions >> static_cast<unsigned>(a)) & 1u; };
  if (auto_) gear_ = std::clamp(gearbox_gear, -1, s_.max_gear);
  if (has(Action::ToggleAutoShift)) auto_ = !auto_;
  // A paddle pull means the driver wants that gear now: it also leaves automatic mode, as
  // tiptronic-style gearboxes do.
  if (has(Action::ShiftUp)) {
    auto_ = false;
    gear_ = std::min(gear_ + 1, s_.max_gear);
  }
  if (has(Action::ShiftDown)) {
    auto_ = false;
    gear_ = std::max(gear_ - 1, -1);
  }
  if (h_pattern_gear) {
    // The stick's position is the gear; only a change of gate takes over, so a paddle shift
    // while the stick rests in neutral is not undone on the next tick.
    const int gate = std::clamp(*h_pattern_gear, -1, s_.max_gear);
    if (!last_h_gate_ || *last_h_gate_ != gate) {
      if (gate != 0 || last_h_gate_) {  // the stick starting in neutral changes nothing
        gear_ = gate;
        auto_ = false;
      }
    }
    last_h_gate_ = gate;
  }
}

}  // namespace input

#pragma once
// Gear selection from a player's controls, shared by the play loop and `esplab run --events`:
// sequential shift actions (paddles, pad buttons, keys) and an H-pattern shifter become
// DriverCommand::gear and auto_shift, the same way whatever the source.
#include <optional>

#include "input/controls.h"

namespace input {

struct GearShifterSettings {
  int max_gear = 6;          // highest forward gear [-]
  int initial_gear = 1;      // requested gear at the start: -1 reverse, 0 neutral, 1..max_gear
  bool initial_auto = true;  // start with the gearbox's own shift policy
};

class GearShifter {
 public:
  explicit GearShifter(const GearShifterSettings& s = {});

  // One tick. `actions` are the ControlFrame's action edges (ShiftUp, ShiftDown,
  // ToggleAutoShift are read). `h_pattern_gear`: nullopt when the device has no H-pattern
  // shifter; otherwise the gate held now (0 = none, i.e. neutral; -1 reverse; 1..max_gear).
  // `gearbox_gear` is the gear the car is in: while shifting is automatic the shifter follows
  // it, so a switch to manual (or a paddle pull, which switches to manual) continues from the
  // gear the car is actually in instead of jumping back to a stale one.
  void update(uint32_t actions, std::optional<int> h_pattern_gear, int gearbox_gear);

  // Writes gear and auto_shift into the command.
  void apply(DriverCommand& c) const {
    c.gear = gear_;
    c.auto_shift = auto_;
  }
  int gear() const { return gear_; }
  bool autoShift() const { return auto_; }

 private:
  GearShifterSettings s_;
  int gear_;
  bool auto_;
  std::optional<int> last_h_gate_;  // the H-pattern gate of the last tick (edge detection)
};

}  // namespace input

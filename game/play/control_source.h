#pragma once
// Where a player's controls come from, one tick at a time: the keyboard (game/play/keyboard.h)
// today, an evdev wheel or pad (input/evdev/) when it is wired in. The play loop calls sample()
// once per physics tick, in tick order, and logs the command it gets, so whatever the source,
// the run is a function of the commands by tick.
#include <string>

#include "input/controls.h"

namespace game::play {

class ControlSource {
 public:
  virtual ~ControlSource() = default;
  // The controls for physics tick `tick` (counted from the start of the current run; it starts
  // again at 0 on a restart). `speed_mps` is the car's speed after the previous tick [m/s], for
  // sources that shape their output with speed (keyboard steering). Actions are edges: reported
  // once, on the tick after the key or button went down. While the loop is paused it calls
  // sample() once per frame for the actions only (the command is not applied).
  virtual input::ControlFrame sample(long long tick, double speed_mps) = 0;
  // Shown on the HUD and stored in the lap book's device column ("keyboard", a device name).
  virtual std::string name() const = 0;
};

}  // namespace game::play

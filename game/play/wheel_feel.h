#pragma once
// What a force-feedback wheel should feel, read from the simulation after a tick: the rack
// torque the tyre model computes (physics::VehicleState::steering_axis_torque_nm), the speed,
// the ABS at work, a wheel on a kerb. The levels come from input::evdev::forceFeedback, a pure
// function; this only gathers its inputs, so it is tested on a headless session.
#include <array>
#include <memory>

#include "game/sim/simulation.h"
#include "input/evdev/force_feedback.h"
#include "tracks/projector.h"

namespace game::play {

class WheelFeel {
 public:
  explicit WheelFeel(std::shared_ptr<const tracks::Track> track);
  input::evdev::ForceFeedbackInputs read(const Simulation& sim);

 private:
  std::shared_ptr<const tracks::Track> track_;  // the projector reads its centre line
  tracks::TrackProjector projector_;
  std::array<int, 4> hints_{-1, -1, -1, -1};  // each wheel's last centre-line segment
  std::array<double, 4> last_x_m_{}, last_y_m_{};  // where it was then (a restart jumps) [m]
};

}  // namespace game::play

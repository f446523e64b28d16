#include "game/play/wheel_feel.h"

#include <cmath>

namespace game::play {

WheelFeel::WheelFeel(std::shared_ptr<const tracks::Track> track)
    : track_(std::move(track)), projector_(*track_) {}

input::evdev::ForceFeedbackInputs WheelFeel::read(const Simulation& sim) {
  const physics::VehicleState& s = sim.state();
  input::evdev::ForceFeedbackInputs in;
  in.aligning_torque_nm = s.steering_axis_torque_nm;
  in.speed_mps = s.speed_mps;
  const esp::Telemetry& tel = sim.controller().telemetry();
  for (bool a : tel.abs_active) in.abs_active = in.abs_active || a;
  // A kerb is the band between a road edge and kerbWidth_m beyond it (tracks/track.h).
  const double kerb = track_->kerbWidth_m();
  if (kerb > 0 && !track_->centreLine().empty()) {
    for (size_t i = 0; i < 4; ++i) {
      const physics::WheelState& w = s.wheels[i];
      if (!w.in_contact) continue;
      // A hint is a local walk from the last answer: after a restart's jump, search afresh.
      if (std::hypot(w.contact_x_m - last_x_m_[i], w.contact_y_m - last_y_m_[i]) > 5) hints_[i] = -1;
      const tracks::Projection p = projector_.project(w.contact_x_m, w.contact_y_m, hints_[i]);
      hints_[i] = p.index;
      last_x_m_[i] = w.contact_x_m;
      last_y_m_[i] = w.contact_y_m;
      const double edge = p.offset_m > 0 ? p.width_left_m : p.width_right_m;
      const double beyond = std::abs(p.offset_m) - edge;
      if (beyond >= 0 && beyond <= kerb) in.kerb_contact = true;
    }
  }
  return in;
}

}  // namespace game::play

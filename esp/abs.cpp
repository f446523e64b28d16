#include "esp/abs.h"

#include <algorithm>

namespace esp {

void Abs::setSettings(const AbsSettings& settings) {
  settings_ = settings;
  if (!settings_.enabled) reset();
}

void Abs::reset() {
  wheels_ = {};
  output_ = {};
  active_ = {};
  buildup_margin_ = {};
}

void Abs::stepWheel(WheelState& w, double request, double slip, double rim_accel, double mu,
                    double dt) const {
  // The slip at a tyre's force peak falls with the friction (snow and ice peak at a few per
  // cent): the slip thresholds shrink with the friction estimate, to 60 % of their dry value.
  AbsSettings s = settings_;
  const double scale = std::clamp(0.6 + 0.4 * (mu - 0.3) / 0.3, 0.6, 1.0);
  s.slip_release *= scale;
  s.slip_reapply *= scale;
  const double decel = -rim_accel;
  auto enter = [&](AbsPhase p) {
    w.phase = p;
    w.phase_time_s = 0;
  };
  auto lockUp = [&](AbsPhase p) {
    w.lock_pressure = w.modelled;
    enter(p);
  };
  auto reapplyPhase = [&] {
    return w.command < s.fast_rise_fraction * w.lock_pressure ? AbsPhase::kIncrease
                                                              : AbsPhase::kSlowReapply;
  };
  w.phase_time_s += dt;

  switch (w.phase) {
    case AbsPhase::kInactive:
      w.command = request;
      if (slip > s.slip_release || (decel > s.wheel_decel_threshold_mps2 && slip > 0.02)) {
        // Start from the pressure the wheel has now, not from the (lagging) request.
        w.command = std::min(w.modelled, request);
        w.satisfied_s = 0;
        lockUp(slip > s.slip_release ? AbsPhase::kDecrease : AbsPhase::kHold);
      }
      break;
    case AbsPhase::kHold:
      if (slip > s.slip_release && rim_accel < s.wheel_accel_threshold_mps2) {
        enter(AbsPhase::kDecrease);
      } else if (decel < s.wheel_decel_threshold_mps2 &&
                 (slip < s.slip_reapply ||
                  (w.phase_time_s >= s.hold_time_s && rim_accel < s.wheel_accel_threshold_mps2))) {
        // Wheel stable again (recovered, or neither diving nor still spinning up): re-apply.
        enter(reapplyPhase());
      }
      break;
    case AbsPhase::kDecrease:
      // Rates are shares of the lock-up pressure, so a cycle looks the same on ice and on dry
      // asphalt (the lock-up pressure scales with mu). Start from the modelled pressure: the
      // command must not run ahead of the lagging wheel pressure into an empty brake.
      w.command = std::max(
          0.0, std::min(w.command, w.modelled) - s.pressure_drop_per_s * w.lock_pressure * dt);
      // A wheel that has stopped diving (rim no longer decelerating) after a full decrease
      // burst is rolling again even if the slip estimate still says otherwise (a speed
      // reference a little high): hold and re-apply rather than leave the brake empty.
      if (rim_accel > s.wheel_accel_threshold_mps2 || slip < s.slip_reapply ||
          (w.phase_time_s > s.max_decrease_time_s && rim_accel > -1.0))
        enter(AbsPhase::kHold);
      break;
    case AbsPhase::kIncrease:
    case AbsPhase::kSlowReapply: {
      const bool fast = w.command < s.fast_rise_fraction * w.lock_pressure;
      w.phase = fast ? AbsPhase::kIncrease : AbsPhase::kSlowReapply;
      w.command +=
          (fast ? s.pressure_fast_rise_per_s : s.pressure_slow_rise_per_s) * w.lock_pressure * dt;
      if (slip > s.slip_release) {
        lockUp(AbsPhase::kDecrease);
      } else if (decel > s.wheel_decel_threshold_mps2) {
        enter(AbsPhase::kHold);  // the wheel starts to dive: stop the rise before it locks
      } else if (w.command >= request) {
        w.satisfied_s += dt;
        if (w.satisfied_s >= s.exit_time_s) enter(AbsPhase::kInactive);
      } else {
        w.satisfied_s = 0;
      }
      break;
    }
  }
  w.command = std::clamp(w.command, 0.0, request);
}

void Abs::update(const std::array<double, 4>& request, const VehicleEstimate& est, double dt) {
  const bool can_act = settings_.enabled && est.speed_mps > settings_.min_speed_mps;
  for (int i = 0; i < 4; ++i) {
    WheelState& w = wheels_[i];
    const double req = std::clamp(request[i], 0.0, 1.0);
    if (!can_act || req <= 0) {
      w.phase = AbsPhase::kInactive;
      w.command = req;
      w.satisfied_s = 0;
    } else {
      stepWheel(w, req, -est.wheel_slip[i], est.wheel_accel_mps2[i], est.mu, dt);
    }
    output_[i] = w.command;
    active_[i] = w.phase != AbsPhase::kInactive;
  }

  if (can_act && settings_.rear_select_low && (active_[kRearLeft] || active_[kRearRight])) {
    const double low = std::min(output_[kRearLeft], output_[kRearRight]);
    output_[kRearLeft] = std::min(output_[kRearLeft], low);
    output_[kRearRight] = std::min(output_[kRearRight], low);
    active_[kRearLeft] = active_[kRearRight] = true;
  }

  for (int i = 0; i < 2; ++i) {
    const int other = 1 - i;
    const bool split = can_act && settings_.yaw_moment_buildup_delay && active_[other] &&
                       wheels_[i].phase == AbsPhase::kInactive && request[i] > 0;
    if (!split) {
      buildup_margin_[i] = 0;
      continue;
    }
    buildup_margin_[i] = buildup_margin_[i] == 0
                             ? settings_.yaw_buildup_offset + 1e-12
                             : buildup_margin_[i] + settings_.yaw_buildup_rate_per_s * dt;
    const double cap = output_[other] + buildup_margin_[i];
    if (output_[i] > cap) {
      output_[i] = cap;
      active_[i] = true;
    }
  }

  // The pressure model follows what is actually sent to the valves.
  for (int i = 0; i < 4; ++i) {
    const double k = dt / (settings_.hydraulic_lag_s + dt);
    wheels_[i].modelled += k * (output_[i] - wheels_[i].modelled);
  }
}

}  // namespace esp

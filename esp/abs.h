#pragma once
// Anti-lock braking: a per-wheel state machine on braking slip and rim deceleration driving the
// classic pressure phases (thesis 2.4.3 names the signals; its own ABS dropped the pressure to
// zero, which it calls slow and unsafe, ch. 5):
//
//   inactive --(slip > release or rim decel > threshold)--> decrease / hold
//   decrease --(wheel re-accelerates or slip < reapply)-->  hold
//   hold     --(slip > release, wheel not recovering)--> decrease
//            --(slip < reapply, or hold time elapsed and the wheel is stable)--> increase
//   increase (fast, up to a fraction of the last lock-up pressure) --> slow re-apply;
//   both: --(slip > release)--> decrease, --(rim decel > threshold)--> hold,
//         --(full request held without slip for exit_time)--> inactive
//
// The ECU does not measure wheel pressure, so it keeps a first-order model of it (hydraulic lag)
// to know where to start the decrease. Output: the allowed brake command per wheel [0, 1].
// Rear select-low keeps the rear axle stable on split mu; the yaw-moment build-up delay limits
// the high-mu front wheel's pressure above the low-mu one so the driver can counter-steer.
#include <array>
#include <cstdint>

#include "esp/estimator.h"
#include "esp/mode.h"

namespace esp {

enum class AbsPhase : std::uint8_t { kInactive, kIncrease, kHold, kDecrease, kSlowReapply };

class Abs {
 public:
  explicit Abs(const AbsSettings& settings) : settings_(settings) {}
  void setSettings(const AbsSettings& settings);
  void reset();

  // request[i]: the brake command wanted on wheel i (driver plus controller) [0, 1].
  void update(const std::array<double, 4>& request, const VehicleEstimate& est, double dt);

  // Allowed brake command per wheel [0, 1], never above the request.
  const std::array<double, 4>& pressure() const { return output_; }
  bool active(int wheel) const { return active_[wheel]; }
  bool anyActive() const { return active_[0] || active_[1] || active_[2] || active_[3]; }
  AbsPhase phase(int wheel) const { return wheels_[wheel].phase; }

 private:
  struct WheelState {
    AbsPhase phase = AbsPhase::kInactive;
    double command = 0;        // pressure command [0, 1]
    double modelled = 0;       // modelled wheel pressure [0, 1]
    double lock_pressure = 1;  // modelled pressure at the last lock-up [0, 1]
    double phase_time_s = 0;   // time in the current phase [s]
    double satisfied_s = 0;    // time at full request without slip [s]
  };
  void stepWheel(WheelState& w, double request, double braking_slip, double rim_accel, double mu,
                 double dt) const;

  AbsSettings settings_;
  std::array<WheelState, 4> wheels_{};
  std::array<double, 4> output_{};
  std::array<bool, 4> active_{};
  std::array<double, 2> buildup_margin_{};  // yaw-moment build-up margin per front wheel
};

}  // namespace esp

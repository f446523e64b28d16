#pragma once
// Traction control for the driven rear axle (thesis 2.4.4 and table 2.2: slip targets 5-25 %).
// The engine handles the axle's mean slip with a PI torque reduction on the accelerator (the
// engine cannot tell the two wheels apart through an open differential); the brake handles a
// single spinning wheel on split mu, which also sends the torque to the wheel that grips.
#include <array>

#include "esp/estimator.h"
#include "esp/mode.h"

namespace esp {

class Tcs {
 public:
  explicit Tcs(const TcsSettings& settings) : settings_(settings) {}
  void setSettings(const TcsSettings& settings);
  void reset();

  void update(const SensorFrame& m, const VehicleEstimate& est, double dt);

  // Multiplier on the driver's accelerator pedal [0, 1]; exactly 1 when not reducing.
  double engineScale() const { return engine_active_ ? 1.0 - engine_reduction_ : 1.0; }
  bool engineActive() const { return engine_active_; }
  // Brake command built by the TCS per wheel (rear only) [0, 1].
  const std::array<double, 4>& activeBrake() const { return brake_; }
  bool active(int wheel) const;

  // Slip above the target (+) for one rear wheel, as used by the controller [-].
  double slipError(const VehicleEstimate& est, double slip) const;

 private:
  TcsSettings settings_;
  double engine_integral_ = 0;
  double engine_reduction_ = 0;
  bool engine_active_ = false;
  std::array<double, 2> brake_integral_{};
  std::array<double, 4> brake_{};
};

}  // namespace esp

#pragma once
// Sensor models between the true vehicle state and the ECU: bias, white noise, quantisation and
// transport delay per channel. The defaults are a plausible production set (MEMS yaw-rate and
// acceleration cluster on CAN, optical steering-angle sensor, active wheel-speed sensors);
// SensorSettings::ideal() passes the truth through. Noise comes from a seeded mt19937_64 with a
// Box-Muller transform written out here, so runs are bit-identical across platforms.
#include <array>
#include <cstdint>
#include <random>
#include <vector>

#include "esp/signals.h"

namespace esp {

struct SensorChannelSettings {
  double bias = 0;       // constant offset [channel unit]
  double noise_std = 0;  // white-noise standard deviation per sample [channel unit], >= 0
  double quantum = 0;    // resolution step [channel unit], 0 = continuous
  double delay_s = 0;    // transport delay [s], 0..0.1
};

struct SensorSettings {
  bool enabled = true;       // false = ideal sensors
  std::uint64_t seed = 997;  // noise seed (each channel draws from one stream, in order)
  // Yaw rate [rad/s]: 0.2 deg/s offset, 0.3 deg/s noise, 0.06 deg/s steps, 10 ms on CAN.
  SensorChannelSettings yaw_rate{0.0035, 0.005, 0.001, 0.010};
  // Lateral / longitudinal acceleration [m/s^2]: 0.05 m/s^2 offset, 0.05 noise, 0.01 steps.
  SensorChannelSettings lat_accel{0.05, 0.05, 0.01, 0.010};
  SensorChannelSettings long_accel{-0.03, 0.05, 0.01, 0.010};
  // Steering-wheel angle [rad]: 0.1 deg resolution, 10 ms.
  SensorChannelSettings steer{0, 0, 0.1 * 3.14159265358979 / 180, 0.010};
  // Wheel speed [rad/s]: 48-tooth tone wheel, ~0.02 rad/s jitter, 2 ms processing.
  SensorChannelSettings wheel_speed{0, 0.02, 0.01, 0.002};

  static SensorSettings ideal() {
    SensorSettings s;
    s.enabled = false;
    return s;
  }
};

class SensorModel {
 public:
  explicit SensorModel(const SensorSettings& settings = {});
  // Call once per simulation tick with the true signals; returns what the ECU reads.
  // Pedals, engine speed and gear pass through unchanged (they come from the engine ECU).
  SensorFrame measure(const SensorFrame& truth);
  void reset();
  const SensorSettings& settings() const { return settings_; }

 private:
  double gaussian();
  double corrupt(const SensorChannelSettings& c, double truth);

  SensorSettings settings_;
  std::mt19937_64 rng_;
  bool has_spare_ = false;
  double spare_ = 0;
  // Measured frames before delay, newest last (a ring over the last kHistory ticks).
  static constexpr int kHistory = 128;
  std::vector<SensorFrame> history_;
  int newest_ = -1;
  int count_ = 0;
};

}  // namespace esp

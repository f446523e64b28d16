#include "esp/sensors.h"

#include <cmath>
#include <numbers>

namespace esp {

SensorModel::SensorModel(const SensorSettings& settings)
    : settings_(settings), rng_(settings.seed), history_(kHistory) {}

void SensorModel::reset() {
  rng_.seed(settings_.seed);
  has_spare_ = false;
  newest_ = -1;
  count_ = 0;
}

double SensorModel::gaussian() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  // 53-bit uniforms in (0, 1]; u1 > 0 keeps the log finite.
  const double u1 = (static_cast<double>(rng_() >> 11) + 1.0) * 0x1.0p-53;
  const double u2 = static_cast<double>(rng_() >> 11) * 0x1.0p-53;
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double phi = 2.0 * std::numbers::pi * u2;
  spare_ = r * std::sin(phi);
  has_spare_ = true;
  return r * std::cos(phi);
}

double SensorModel::corrupt(const SensorChannelSettings& c, double truth) {
  double v = truth + c.bias;
  if (c.noise_std > 0) v += c.noise_std * gaussian();
  if (c.quantum > 0) v = c.quantum * std::round(v / c.quantum);
  return v;
}

SensorFrame SensorModel::measure(const SensorFrame& truth) {
  if (!settings_.enabled) return truth;
  SensorFrame m = truth;
  m.yaw_rate_radps = corrupt(settings_.yaw_rate, truth.yaw_rate_radps);
  m.lat_accel_mps2 = corrupt(settings_.lat_accel, truth.lat_accel_mps2);
  m.long_accel_mps2 = corrupt(settings_.long_accel, truth.long_accel_mps2);
  m.steer_wheel_rad = corrupt(settings_.steer, truth.steer_wheel_rad);
  for (double& w : m.wheel_speed_radps) w = corrupt(settings_.wheel_speed, w);

  newest_ = (newest_ + 1) % kHistory;
  history_[newest_] = m;
  if (count_ < kHistory) ++count_;

  // Each channel reads the newest sample at least its delay old (oldest kept if none is).
  auto delayed = [&](double delay_s) -> const SensorFrame& {
    const double cutoff = truth.time_s - delay_s + 1e-9;
    int idx = newest_;
    for (int k = 0; k < count_; ++k) {
      idx = (newest_ - k + kHistory) % kHistory;
      if (history_[idx].time_s <= cutoff) break;
    }
    return history_[idx];
  };
  SensorFrame out = truth;
  out.yaw_rate_radps = delayed(settings_.yaw_rate.delay_s).yaw_rate_radps;
  out.lat_accel_mps2 = delayed(settings_.lat_accel.delay_s).lat_accel_mps2;
  out.long_accel_mps2 = delayed(settings_.long_accel.delay_s).long_accel_mps2;
  out.steer_wheel_rad = delayed(settings_.steer.delay_s).steer_wheel_rad;
  out.wheel_speed_radps = delayed(settings_.wheel_speed.delay_s).wheel_speed_radps;
  return out;
}

}  // namespace esp

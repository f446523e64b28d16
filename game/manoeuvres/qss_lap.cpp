#include "game/manoeuvres/qss_lap.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace game {

namespace {

// Linear interpolation of one column of the envelope against speed, held beyond the ends.
template <class Get>
double interpolate(const std::vector<EnvelopeRow>& rows, double v, Get get) {
  if (rows.empty()) return 0;
  if (v <= rows.front().speed_mps) return get(rows.front());
  if (v >= rows.back().speed_mps) return get(rows.back());
  const auto hi = std::upper_bound(rows.begin(), rows.end(), v,
                                   [](double x, const EnvelopeRow& r) { return x < r.speed_mps; });
  const auto lo = hi - 1;
  const double f = (v - lo->speed_mps) / (hi->speed_mps - lo->speed_mps);
  return get(*lo) + f * (get(*hi) - get(*lo));
}

// Share of a longitudinal limit left while a_y of a_y,max is used (friction ellipse) [-].
double ellipseFactor(double a_y, double a_y_max) {
  if (a_y_max <= 0) return 0;
  const double u = a_y / a_y_max;
  return u >= 1 ? 0.0 : std::sqrt(1 - u * u);
}

}  // namespace

double Envelope::latMax(double v) const {
  return interpolate(rows, v, [](const EnvelopeRow& r) { return r.lat_max_mps2; });
}
double Envelope::accelMax(double v) const {
  return interpolate(rows, v, [](const EnvelopeRow& r) { return r.accel_max_mps2; });
}
double Envelope::brakeMax(double v) const {
  return interpolate(rows, v, [](const EnvelopeRow& r) { return r.brake_max_mps2; });
}
double Envelope::topSpeed() const {
  if (top_speed_mps > 0) return top_speed_mps;
  return rows.empty() ? 0.0 : rows.back().speed_mps;
}

double lateralLimitSpeed(const Envelope& e, double k, int iterations) {
  const double v_top = e.topSpeed();
  if (k <= 0) return v_top;
  // v = sqrt(a_y,max(v)/|κ|) from the top speed down: a_y,max changes slowly with v, so the
  // iteration contracts; should it oscillate, the lower of the last two steps is kept.
  double v = v_top, prev = v_top;
  for (int i = 0; i < iterations; ++i) {
    const double next = std::min(v_top, std::sqrt(std::max(0.0, e.latMax(v)) / k));
    prev = v;
    v = next;
    if (std::abs(v - prev) < 1e-9) break;
  }
  return std::min(v, prev);  // the lower of the last two: never above the limit
}

QssResult solveQss(const std::vector<QssLinePoint>& line, const Envelope& e, const QssSettings& s) {
  const size_t n = line.size();
  if (n < 2) throw std::invalid_argument("QSS line needs at least two points");
  if (e.rows.empty()) throw std::invalid_argument("QSS envelope has no rows");
  for (size_t i = 1; i < n; ++i)
    if (!(line[i].s_m > line[i - 1].s_m))
      throw std::invalid_argument("QSS line: s_m must increase (point " + std::to_string(i) + ")");
  const double g = s.gravity_mps2;
  // ds of the step from point i to the next (closed: the last point's step closes the loop).
  auto ds = [&](size_t i) { return i + 1 < n ? line[i + 1].s_m - line[i].s_m : s.closing_ds_m; };

  QssResult r;
  r.lateral_mps.resize(n);
  for (size_t i = 0; i < n; ++i)
    r.lateral_mps[i] = lateralLimitSpeed(e, std::abs(line[i].curvature_1pm), s.lateral_iterations);
  std::vector<double> v = r.lateral_mps;
  auto lonFactor = [&](size_t i, double vi) {
    return ellipseFactor(vi * vi * std::abs(line[i].curvature_1pm), e.latMax(vi));
  };
  // The acceleration at point i (at speed vi) carries the car over the step to i+1.
  auto accelStep = [&](size_t i, double vi) {
    const double a = e.accelMax(vi) * lonFactor(i, vi) - g * line[i].grade;
    return std::sqrt(std::max(0.0, vi * vi + 2 * a * ds(i)));
  };
  // Backwards: the speed at i from which braking reaches v_next at i+1 over the step.
  auto brakeStep = [&](size_t i, double v_next) {
    const double b = e.brakeMax(v_next) * lonFactor(i + 1 < n ? i + 1 : 0, v_next) + g * line[i].grade;
    return std::sqrt(std::max(0.0, v_next * v_next + 2 * std::max(0.0, b) * ds(i)));
  };

  if (s.closed) {
    // From the slowest lateral point, twice round: after one lap every point has seen the
    // whole loop's history; the second lap joins the end to the start.
    const size_t k = size_t(std::min_element(v.begin(), v.end()) - v.begin());
    for (size_t step = 0; step < 2 * n; ++step) {
      const size_t i = (k + step) % n, j = (i + 1) % n;
      v[j] = std::min(v[j], accelStep(i, v[i]));
    }
    for (size_t step = 0; step < 2 * n; ++step) {
      const size_t j = (k + n - step % n) % n, i = (j + n - 1) % n;
      v[i] = std::min(v[i], brakeStep(i, v[j]));
    }
  } else {
    if (s.start_speed_mps >= 0) v[0] = std::min(v[0], s.start_speed_mps);
    if (s.end_speed_mps >= 0) v[n - 1] = std::min(v[n - 1], s.end_speed_mps);
    for (size_t i = 0; i + 1 < n; ++i) v[i + 1] = std::min(v[i + 1], accelStep(i, v[i]));
    for (size_t i = n - 1; i-- > 0;) v[i] = std::min(v[i], brakeStep(i, v[i + 1]));
  }

  // Time: for a constant acceleration over a step the mean speed is the mean of its ends, so
  // each step's 2·ds/(v_i + v_j) is exact for constant-a profiles.
  const size_t steps = s.closed ? n : n - 1;
  for (size_t i = 0; i < steps; ++i) {
    const size_t j = (i + 1) % n;
    const double d = ds(i);
    r.length_m += d;
    const double vm = v[i] + v[j];
    r.lap_s += vm > 0 ? 2 * d / vm : std::numeric_limits<double>::infinity();
  }
  r.min_speed_mps = *std::min_element(v.begin(), v.end());
  r.max_speed_mps = *std::max_element(v.begin(), v.end());
  r.speed_mps = std::move(v);
  return r;
}

}  // namespace game

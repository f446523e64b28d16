#include "tracks/lap_timer.h"

#include <algorithm>
#include <cmath>

namespace tracks {

LapTimer::LapTimer(const Track& track, LapTimerSettings settings)
    : track_(track), settings_(settings), projector_(track) {
  owed_.assign(track_.sectors().size() + 1, 0);
}

std::optional<LapTimer::Crossing> LapTimer::crossing(const TimingLine& line, double t0, double x0,
                                                     double y0, double t1, double x1,
                                                     double y1) const {
  // Solve P0 + u (P1 - P0) = A + v (B - A) for u in [0, 1), v in [0, 1].
  const double mx = x1 - x0, my = y1 - y0;
  const double lx = line.bx_m - line.ax_m, ly = line.by_m - line.ay_m;
  const double den = mx * ly - my * lx;
  if (std::abs(den) < 1e-15) return std::nullopt;
  const double qx = line.ax_m - x0, qy = line.ay_m - y0;
  const double u = (qx * ly - qy * lx) / den;
  const double v = (qx * my - qy * mx) / den;
  if (u < 0 || u >= 1 || v < 0 || v > 1) return std::nullopt;
  return Crossing{t0 + u * (t1 - t0), mx * line.forward_x + my * line.forward_y > 0};
}

void LapTimer::onLine(int line, double t) {
  const int sectors = static_cast<int>(track_.sectors().size());
  const bool closed = track_.isClosed();
  // Open track: the last sector line is the finish.
  const int finish = closed ? -1 : sectors - 1;
  const int intermediate = closed ? sectors : sectors - 1;
  if (line == -1) {
    if (running_ && closed) {
      LapRecord lap;
      lap.number = static_cast<int>(laps_.size()) + 1;
      lap.start_time_s = lap_start_s_;
      lap.time_s = t - lap_start_s_;
      lap.sector_times_s = splits_;
      lap.cut = cut_ || next_sector_ < intermediate;  // a sector line was skipped
      laps_.push_back(lap);
    }
    if (!closed && (running_ || finished_)) return;  // one run per open track
    running_ = true;
    cut_ = false;
    lap_start_s_ = t;
    next_sector_ = 0;
    splits_.clear();
    return;
  }
  if (!running_) return;
  if (line == finish) {
    LapRecord lap;
    lap.number = 1;
    lap.start_time_s = lap_start_s_;
    lap.time_s = t - lap_start_s_;
    lap.sector_times_s = splits_;
    lap.cut = cut_ || next_sector_ < intermediate;
    laps_.push_back(lap);
    running_ = false;
    finished_ = true;
    return;
  }
  if (line < next_sector_) return;       // already passed this lap
  if (line > next_sector_) cut_ = true;  // skipped one
  splits_.resize(line, std::nan(""));
  splits_.push_back(t - lap_start_s_);
  next_sector_ = line + 1;
}

void LapTimer::update(double t_s, double x_m, double y_m) {
  const Projection p = projector_.project(x_m, y_m, has_last_ ? last_proj_.index : -1);
  if (running_) {
    const double excess = std::max(p.offset_m - p.width_left_m, -p.width_right_m - p.offset_m);
    if (excess > track_.kerbWidth_m() + settings_.cut_margin_m) cut_ = true;
  }
  if (has_last_) {
    struct Event {
      double t;
      int line;
    };
    std::vector<Event> events;
    const int sectors = static_cast<int>(track_.sectors().size());
    for (int k = -1; k < sectors; ++k) {
      const TimingLine& line = k < 0 ? track_.startFinish() : track_.sectors()[k];
      const auto c = crossing(line, last_t_, last_x_, last_y_, t_s, x_m, y_m);
      if (!c) continue;
      int& owed = owed_[k + 1];
      if (!c->forward) {
        ++wrong_direction_;
        ++owed;
        continue;
      }
      if (owed > 0) {
        --owed;
        continue;
      }
      events.push_back({c->t, k});
    }
    std::sort(events.begin(), events.end(),
              [](const Event& a, const Event& b) { return a.t < b.t; });
    for (const Event& e : events) onLine(e.line, e.t);
  }
  has_last_ = true;
  last_t_ = t_s;
  last_x_ = x_m;
  last_y_ = y_m;
  last_proj_ = p;
}

std::optional<double> LapTimer::bestLap_s() const {
  std::optional<double> best;
  for (const LapRecord& l : laps_)
    if (!l.cut && (!best || l.time_s < *best)) best = l.time_s;
  return best;
}

}  // namespace tracks

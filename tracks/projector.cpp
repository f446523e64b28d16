#include "tracks/projector.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace tracks {

TrackProjector::TrackProjector(const std::vector<LinePoint>& line, bool closed)
    : line_(line), closed_(closed) {
  segments_ = std::max(0, static_cast<int>(line_.size()) - 1);
  if (segments_ == 0) return;
  double max_x = -1e300, max_y = -1e300;
  min_x_ = min_y_ = 1e300;
  for (const LinePoint& p : line_) {
    min_x_ = std::min(min_x_, p.x_m);
    min_y_ = std::min(min_y_, p.y_m);
    max_x = std::max(max_x, p.x_m);
    max_y = std::max(max_y, p.y_m);
  }
  nx_ = std::max(1, static_cast<int>((max_x - min_x_) / cell_m_) + 1);
  ny_ = std::max(1, static_cast<int>((max_y - min_y_) / cell_m_) + 1);
  std::vector<std::vector<int>> buckets(static_cast<size_t>(nx_) * ny_);
  for (int k = 0; k < segments_; ++k) {
    const LinePoint &a = line_[k], &b = line_[k + 1];
    const int i0 =
        std::clamp(static_cast<int>((std::min(a.x_m, b.x_m) - min_x_) / cell_m_), 0, nx_ - 1);
    const int i1 =
        std::clamp(static_cast<int>((std::max(a.x_m, b.x_m) - min_x_) / cell_m_), 0, nx_ - 1);
    const int j0 =
        std::clamp(static_cast<int>((std::min(a.y_m, b.y_m) - min_y_) / cell_m_), 0, ny_ - 1);
    const int j1 =
        std::clamp(static_cast<int>((std::max(a.y_m, b.y_m) - min_y_) / cell_m_), 0, ny_ - 1);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) buckets[static_cast<size_t>(j) * nx_ + i].push_back(k);
  }
  bucket_start_.assign(buckets.size() + 1, 0);
  for (size_t b = 0; b < buckets.size(); ++b)
    bucket_start_[b + 1] = bucket_start_[b] + static_cast<int>(buckets[b].size());
  bucket_segments_.reserve(bucket_start_.back());
  for (const auto& b : buckets) bucket_segments_.insert(bucket_segments_.end(), b.begin(), b.end());
}

void TrackProjector::testSegment(int seg, double x, double y, Candidate& best) const {
  const LinePoint &a = line_[seg], &b = line_[seg + 1];
  const double dx = b.x_m - a.x_m, dy = b.y_m - a.y_m;
  const double len2 = dx * dx + dy * dy;
  double t = len2 > 0 ? ((x - a.x_m) * dx + (y - a.y_m) * dy) / len2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  const double ex = a.x_m + t * dx - x, ey = a.y_m + t * dy - y;
  const double d2 = ex * ex + ey * ey;
  if (d2 < best.dist2) best = {d2, seg, t};
}

Projection TrackProjector::finish(const Candidate& c, double x, double y) const {
  Projection p;
  if (c.seg < 0) return p;
  const LinePoint &a = line_[c.seg], &b = line_[c.seg + 1];
  const double dx = b.x_m - a.x_m, dy = b.y_m - a.y_m;
  const double len = std::hypot(dx, dy);
  const double fx = a.x_m + c.t * dx, fy = a.y_m + c.t * dy;
  p.s_m = a.s_m + c.t * (b.s_m - a.s_m);
  p.distance_m = std::sqrt(c.dist2);
  // Sign from the segment's left normal; exact distance as magnitude.
  const double side = len > 0 ? (dx * (y - fy) - dy * (x - fx)) / len : 0;
  p.offset_m = side >= 0 ? p.distance_m : -p.distance_m;
  p.index = c.seg;
  p.width_left_m = a.width_left_m + c.t * (b.width_left_m - a.width_left_m);
  p.width_right_m = a.width_right_m + c.t * (b.width_right_m - a.width_right_m);
  p.z_m = a.z_m + c.t * (b.z_m - a.z_m);
  p.heading_rad = std::atan2(dy, dx);
  return p;
}

Projection TrackProjector::project(double x, double y, int hint) const {
  Candidate best;
  if (segments_ == 0) return {};
  if (hint >= 0) {
    // Local window around the hint; accept it if the minimum lies inside the window (a true
    // local minimum), otherwise fall back to the global search.
    constexpr int kWindow = 8;  // the hint is last tick's segment: the car has moved a fraction of one
    for (int d = -kWindow; d <= kWindow; ++d) {
      int k = hint + d;
      if (closed_)
        k = ((k % segments_) + segments_) % segments_;
      else if (k < 0 || k >= segments_)
        continue;
      testSegment(k, x, y, best);
    }
    int dist_from_hint = std::abs(best.seg - hint);
    if (closed_) dist_from_hint = std::min(dist_from_hint, segments_ - dist_from_hint);
    const bool at_open_end = !closed_ && (best.seg == 0 || best.seg == segments_ - 1);
    if (dist_from_hint < kWindow || at_open_end) return finish(best, x, y);
    best = {};
  }
  // Ring search over buckets: stop once the ring's nearest possible distance exceeds the best.
  const int ci = std::clamp(static_cast<int>(std::floor((x - min_x_) / cell_m_)), 0, nx_ - 1);
  const int cj = std::clamp(static_cast<int>(std::floor((y - min_y_) / cell_m_)), 0, ny_ - 1);
  // Distance from the query to its (clamped) start bucket, so far-away points terminate too.
  const double bx0 = min_x_ + ci * cell_m_, by0 = min_y_ + cj * cell_m_;
  const double outside = std::hypot(std::max({bx0 - x, 0.0, x - bx0 - cell_m_}),
                                    std::max({by0 - y, 0.0, y - by0 - cell_m_}));
  const int max_ring = std::max(nx_, ny_);
  for (int ring = 0; ring <= max_ring; ++ring) {
    if (best.seg >= 0) {
      const double reach = outside + (ring - 1) * cell_m_;
      if (reach > 0 && reach * reach > best.dist2) break;
    }
    for (int j = cj - ring; j <= cj + ring; ++j) {
      if (j < 0 || j >= ny_) continue;
      const bool edge_row = j == cj - ring || j == cj + ring;
      for (int i = ci - ring; i <= ci + ring; i += (edge_row ? 1 : 2 * ring)) {
        if (i >= 0 && i < nx_) {
          const size_t b = static_cast<size_t>(j) * nx_ + i;
          for (int q = bucket_start_[b]; q < bucket_start_[b + 1]; ++q)
            testSegment(bucket_segments_[q], x, y, best);
        }
        if (ring == 0) break;
      }
    }
  }
  return finish(best, x, y);
}

LinePoint TrackProjector::pointAt(double s) const {
  if (line_.empty()) return {};
  const double len = length_m();
  if (closed_ && len > 0) s -= std::floor(s / len) * len;
  s = std::clamp(s, 0.0, len);
  auto it = std::upper_bound(line_.begin(), line_.end(), s,
                             [](double v, const LinePoint& p) { return v < p.s_m; });
  if (line_.size() < 2) return line_[0];
  const size_t k = static_cast<size_t>(
      std::clamp<std::ptrdiff_t>(it - line_.begin() - 1, 0, std::ssize(line_) - 2));
  const LinePoint &a = line_[k], &b = line_[k + 1];
  const double f = b.s_m > a.s_m ? (s - a.s_m) / (b.s_m - a.s_m) : 0;
  LinePoint p;
  p.x_m = a.x_m + f * (b.x_m - a.x_m);
  p.y_m = a.y_m + f * (b.y_m - a.y_m);
  p.z_m = a.z_m + f * (b.z_m - a.z_m);
  p.s_m = s;
  p.heading_rad =
      a.heading_rad + f * std::remainder(b.heading_rad - a.heading_rad, 2 * std::numbers::pi);
  p.curvature_1pm = a.curvature_1pm + f * (b.curvature_1pm - a.curvature_1pm);
  p.width_left_m = a.width_left_m + f * (b.width_left_m - a.width_left_m);
  p.width_right_m = a.width_right_m + f * (b.width_right_m - a.width_right_m);
  return p;
}

}  // namespace tracks

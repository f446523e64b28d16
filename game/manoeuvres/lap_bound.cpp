#include "game/manoeuvres/lap_bound.h"

#include <cmath>

namespace game {

std::vector<QssLinePoint> qssLine(const std::vector<tracks::LinePoint>& line, bool closed) {
  const size_t n = line.size();
  std::vector<QssLinePoint> out(n);
  auto dist = [&](size_t a, size_t b) {
    return std::hypot(line[b].x_m - line[a].x_m, line[b].y_m - line[a].y_m);
  };
  for (size_t i = 0; i < n; ++i) {
    out[i].s_m = line[i].s_m;
    out[i].curvature_1pm = line[i].curvature_1pm;
    if (n < 2) continue;
    size_t a = i, b = i;
    if (closed) {
      a = (i + n - 1) % n;
      b = (i + 1) % n;
    } else {
      a = i > 0 ? i - 1 : i;
      b = i + 1 < n ? i + 1 : i;
    }
    const double d = dist(a, i) + dist(i, b);
    out[i].grade = d > 0 ? (line[b].z_m - line[a].z_m) / d : 0.0;
  }
  return out;
}

QssResult lineLapBound(const std::vector<tracks::LinePoint>& line, bool closed, const Envelope& envelope) {
  QssSettings s;
  s.closed = closed;
  if (closed && line.size() >= 2)
    s.closing_ds_m = std::hypot(line.front().x_m - line.back().x_m, line.front().y_m - line.back().y_m);
  return solveQss(qssLine(line, closed), envelope, s);
}

}  // namespace game

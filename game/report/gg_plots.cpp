#include "game/report/gg_plots.h"

#include <algorithm>
#include <cstdio>

#include "game/report/plots.h"

namespace game {

namespace {

std::string stemOf(const std::string& path) {
  return path.size() > 4 && path.substr(path.size() - 4) == ".png" ? path.substr(0, path.size() - 4) : path;
}

std::string kmh(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.0f km/h", v);
  return b;
}

}  // namespace

std::string writeGgPlots(const GgEnvelopeResult& r, const std::string& png_path) {
  const std::string stem = stemOf(png_path);
  // g-g diagram: per combined speed, the measured points from full acceleration round through
  // the pure lateral limit to full braking (left turns), mirrored to the right for the picture.
  Plot gg;
  gg.title = "g-g diagram (measured, left turns mirrored)";
  gg.x_label = "lateral acceleration a#dy#u [m/s#u2#d]";
  gg.y_label = "longitudinal acceleration a#dx#u [m/s#u2#d]";
  gg.equal_aspect = true;
  gg.width_px = 900;
  gg.height_px = 700;
  PlotPoints lost{"not held", {}, {}, 3};
  for (double v : [&] {
         std::vector<double> speeds;
         for (const GgCombinedPoint& p : r.combined)
           if (std::find(speeds.begin(), speeds.end(), p.speed_kmh) == speeds.end()) speeds.push_back(p.speed_kmh);
         return speeds;
       }()) {
    std::vector<const GgCombinedPoint*> acc, brk;
    for (const GgCombinedPoint& p : r.combined) {
      if (p.speed_kmh != v) continue;
      if (!p.held) {
        lost.x.push_back(p.ay_mps2);
        lost.y.push_back(p.ax_mps2);
        continue;
      }
      (p.braking ? brk : acc).push_back(&p);
    }
    auto byFraction = [](const GgCombinedPoint* a, const GgCombinedPoint* b) { return a->lat_fraction < b->lat_fraction; };
    std::sort(acc.begin(), acc.end(), byFraction);
    std::sort(brk.begin(), brk.end(), byFraction);
    PlotLine line{kmh(v), {}, {}, -1, 1.6, false};
    for (const auto* p : acc) line.x.push_back(p->ay_mps2), line.y.push_back(p->ax_mps2);
    // Between them the pure lateral limit at this speed (from the rows).
    const double lat = r.envelope().latMax(v / 3.6);
    line.x.push_back(lat), line.y.push_back(0.0);
    for (auto it = brk.rbegin(); it != brk.rend(); ++it) line.x.push_back((*it)->ay_mps2), line.y.push_back((*it)->ax_mps2);
    // Mirror: the same points with a_y negated, in reverse order, closing the loop.
    const size_t n = line.x.size();
    for (size_t i = n; i-- > 0;) line.x.push_back(-line.x[i]), line.y.push_back(line.y[i]);
    if (n > 0) line.x.push_back(line.x.front()), line.y.push_back(line.y.front());
    gg.lines.push_back(std::move(line));
  }
  if (!lost.x.empty()) gg.points.push_back(lost);
  writePlot(gg, stem);

  // Limits against speed.
  Plot sp;
  sp.title = "measured limits against speed (flat pad)";
  sp.x_label = "speed [km/h]";
  sp.y_label = "acceleration [m/s#u2#d]";
  PlotLine lat{"lateral max", {}, {}, -1, 1.8, false}, acc{"accel max (best gear)", {}, {}, -1, 1.8, false},
      brk{"braking max", {}, {}, -1, 1.8, false};
  for (const GgRow& row : r.rows) {
    lat.x.push_back(row.speed_kmh), lat.y.push_back(row.lat_max_mps2);
    acc.x.push_back(row.speed_kmh), acc.y.push_back(row.accel_max_mps2);
    brk.x.push_back(row.speed_kmh), brk.y.push_back(row.brake_max_mps2);
  }
  sp.lines = {lat, acc, brk};
  // One dashed line per gear: the acceleration it gives where it covers the speed.
  int max_gear = 0;
  for (const GgRow& row : r.rows)
    for (const GgGearAccel& g : row.accel_by_gear) max_gear = std::max(max_gear, g.gear);
  for (int gear = 1; gear <= max_gear; ++gear) {
    PlotLine l{"gear " + std::to_string(gear), {}, {}, -1, 1.0, true};
    for (const GgRow& row : r.rows)
      for (const GgGearAccel& g : row.accel_by_gear)
        if (g.gear == gear) l.x.push_back(row.speed_kmh), l.y.push_back(g.accel_mps2);
    if (!l.x.empty()) sp.lines.push_back(std::move(l));
  }
  writePlot(sp, stem + "-speed");
  return stem + "-speed.png";
}

}  // namespace game

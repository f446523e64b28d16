// Highest passing entry speed of a cone course, as the test is run on a proving ground: raise
// the entry speed in 4 km/h steps from 20 km/h until a run fails, then bisect between the last
// pass and that failure to 0.25 km/h (ESP modes differ by about a km/h at a course's limit).
#include <chrono>
#include <stdexcept>

#include "game/manoeuvres/manoeuvre.h"

namespace game {

RunResult findMaxPassSpeed(const RunSettings& rs, TrackLibrary& library) {
  const ManoeuvreInfo& info = findManoeuvre(rs.manoeuvre);
  if (!info.accepts(kOptionFindMaxSpeed) || !info.make)
    throw std::invalid_argument("no limit search for '" + rs.manoeuvre + "'");
  const auto t0 = std::chrono::steady_clock::now();
  RunSettings s = rs;
  s.find_max_speed = false;
  double simulated = 0, setup = 0;
  auto attempt = [&](double v, RunResult& out) {
    s.speed_kmh = v;
    out = runOnce(info, s, library);
    simulated += out.simulated_s;
    setup += out.setup_s;
    return out.completed && out.results.value("pass", false);
  };
  auto finish = [&](RunResult r, const nlohmann::json& max_pass) {
    r.results[kMaxPassSpeedMetric] = max_pass;
    r.simulated_s = simulated;
    r.setup_s = setup;
    r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
  };
  constexpr double kFirst_kmh = 20, kStep_kmh = 4, kLast_kmh = 150, kResolution_kmh = 0.25;
  RunResult best, last;
  if (!attempt(kFirst_kmh, best)) return finish(std::move(best), nullptr);
  double lo = kFirst_kmh, hi = 0;
  for (double v = kFirst_kmh + kStep_kmh; v <= kLast_kmh; v += kStep_kmh) {
    if (!attempt(v, last)) {
      hi = v;
      break;
    }
    lo = v;
    best = std::move(last);
  }
  if (hi == 0) {  // passes at every speed tried: the limit lies beyond the search
    best.results["max_pass_speed_capped"] = true;
    return finish(std::move(best), lo);
  }
  while (hi - lo > kResolution_kmh) {
    const double mid = 0.5 * (lo + hi);
    if (attempt(mid, last)) {
      lo = mid;
      best = std::move(last);
    } else {
      hi = mid;
    }
  }
  return finish(std::move(best), lo);
}

}  // namespace game

// `esplab car-test`: the bare car's test sheet on a flat test ground; `--gg` adds the g-g-v envelope.
#include <cmath>
#include <cstdio>

#include "common/units.h"
#include "game/cli/commands.h"
#include "game/cli/json_output.h"
#include "game/manoeuvres/car_test.h"
#include "game/manoeuvres/gg_envelope.h"
#include "game/manoeuvres/lap_bound.h"
#include "game/manoeuvres/track_library.h"
#include "game/sim/simulation.h"
#include "game/report/gg_plots.h"

namespace game {

namespace {

void printSheet(const physics::CarSettings& car, const CarTestSettings& s, const CarTestResult& r) {
  const double limit = (100 / 3.6) * (100 / 3.6) / (2 * s.mu * units::kGravity_mps2);
  std::printf("%s on a flat test ground, peak mu %.2f (no ABS, TCS or ESP)\n", car.name.c_str(), s.mu);
  if (std::isfinite(r.zero_to_100_s))
    std::printf("  0-100 km/h                 %7.2f s\n", r.zero_to_100_s);
  else
    std::printf("  0-100 km/h                 not reached in %.0f s\n",
                s.zero_to_100_max_time_s);
  std::printf("  top speed                  %7.1f km/h (%s)\n", r.top_speed_kmh,
              toString(r.top_speed_end));
  std::printf("  100-0 km/h, wheels locked  %7.1f m   (mean %.2f m/s^2 = %.2f g; tyre sliding mu %.2f)\n",
              r.brake_100_0_locked_m, r.brake_locked_decel_mps2, r.brake_locked_decel_mps2 / units::kGravity_mps2,
              r.sliding_mu);
  std::printf("  100-0 km/h, best pedal     %7.1f m   (pedal %.2f; physical limit v^2/2mu g = %.1f m)\n",
              r.brake_100_0_best_m, r.brake_best_pedal, limit);
  std::printf("  max lateral acceleration   %7.2f m/s^2 = %.2f g (200 m circle)\n",
              r.max_lateral_accel_mps2, r.max_lateral_accel_mps2 / units::kGravity_mps2);
  std::printf("  understeer gradient        %7.2f deg/g (road-wheel angle, constant radius)\n",
              r.understeer_gradient_deg_per_g);
  std::printf("  simulated %.0f s in %.2f s wall (%.0fx real time)\n", r.simulated_s, r.wall_s,
              r.simulated_s / r.wall_s);
}

void printEnvelope(const GgEnvelopeResult& e, const GgSettings& s) {
  std::printf("g-g-v envelope on a flat pad, peak mu %.2f (speed-held steer sweep; flying starts per gear; "
              "constant pedals)\n", s.mu);
  std::printf("  speed    lateral left/right    accel (gear)   brake (pedal)   [m/s^2]\n");
  for (const GgRow& r : e.rows)
    std::printf("  %5.0f    %6.2f / %6.2f        %6.2f (%d)%s    %6.2f (%.2f)\n", r.speed_kmh, r.lat_left_mps2,
                r.lat_right_mps2, r.accel_max_mps2, r.accel_gear, r.accel_traction_limited ? "T" : " ",
                r.brake_max_mps2, r.brake_pedal);
  std::printf("  (T: traction-limited, slip control eased the throttle; top speed from the rows %.0f km/h)\n",
              e.top_speed_kmh);
  if (!e.combined.empty()) {
    std::printf("  combined, left turns: speed  a_y/a_y,max   braking a_x, a_y   accelerating a_x, a_y\n");
    for (size_t i = 0; i + 1 < e.combined.size(); i += 2) {
      const GgCombinedPoint& b = e.combined[i];
      const GgCombinedPoint& a = e.combined[i + 1];
      std::printf("                       %5.0f  %5.2f         %6.2f, %5.2f%s    %6.2f, %5.2f%s\n", b.speed_kmh,
                  b.lat_fraction, b.ax_mps2, b.ay_mps2, b.held ? " " : "*", a.ax_mps2, a.ay_mps2,
                  a.held ? " " : "*");
    }
    std::printf("  (*: not steady cornering: |beta| > 7 deg or spun)\n");
  }
  std::printf("  simulated %.0f s in %.2f s wall on %d threads\n", e.simulated_s, e.wall_s, s.threads);
}

}  // namespace

void addCarTestCommand(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("car-test", "Test sheet of the bare car (no ABS/TCS/ESP) on a flat test ground");
  struct Options {
    double mu = 1.0;
    std::string car;
    std::string json;
    bool gg = false;
    bool gg_only = false;
    std::string gg_plot;
    std::vector<std::string> qss_tracks;
  };
  auto opt = std::make_shared<Options>();
  cmd->add_option("--mu", opt->mu, "Peak friction of the test ground (1.0 dry asphalt, 0.4 packed snow)")
      ->check(CLI::Range(0.05, 1.5));
  cmd->add_option("--car", opt->car, "Car file (JSON) or built-in car name");
  cmd->add_option("--json", opt->json, "Write the figures as JSON to FILE ('-' for stdout)");
  cmd->add_flag("--gg", opt->gg,
                "Also measure the g-g-v envelope: lateral, acceleration, braking and combined limits by speed");
  cmd->add_flag("--gg-only", opt->gg_only, "Measure only the g-g-v envelope, not the rest of the sheet");
  cmd->add_option("--gg-plot", opt->gg_plot,
                  "Plot the envelope (implies --gg): the g-g diagram to FILE.png, the limits against speed to "
                  "FILE-speed.png");
  cmd->add_option("--qss-track", opt->qss_tracks,
                  "With the envelope (implies --gg): the QSS lap bound on this track's racing line (built-in "
                  "name, .json or circuit .csv; repeatable), with the full envelope and with the race runs' subset");
  cmd->callback([opt, &exit_code]() {
    const physics::CarSettings car = opt->car.empty() ? physics::loadCar(physics::defaultCarPath())
                                                      : physics::loadCar(opt->car);
    CarTestSettings s;
    s.mu = opt->mu;
    const bool gg = opt->gg || opt->gg_only || !opt->gg_plot.empty() || !opt->qss_tracks.empty();
    CarTestResult r;
    nlohmann::json j;
    if (!opt->gg_only) {
      r = runCarTest(car, s);
      j = toJson(r, s, car);
      if (opt->json != "-") printSheet(car, s, r);
    } else {
      j = {{"car", car.name}, {"mu", s.mu}, {"step_s", s.step_s}};
    }
    if (gg) {
      GgSettings gs;
      gs.mu = s.mu;
      gs.step_s = s.step_s;
      const GgEnvelopeResult e = measureGgEnvelope(car, gs);
      const nlohmann::json ej = toJson(e);
      j["gg_envelope"] = ej["rows"];
      j["gg_combined"] = ej["combined"];
      j["gg_top_speed_kmh"] = ej["top_speed_kmh"];
      j["gg_timing"] = ej["timing"];
      for (const std::string& f : e.failures) r.failures.push_back("g-g envelope: " + f);
      if (opt->json != "-") printEnvelope(e, gs);
      if (!opt->qss_tracks.empty()) {
        // The same line and cache the race runs use (TrackLibrary), the envelope at --mu.
        TrackLibrary library;
        const std::string car_path = opt->car.empty() ? physics::defaultCarPath() : opt->car;
        const auto subset = library.lapBoundEnvelope(car, fileHash(car_path), s.mu);
        const Envelope full = e.envelope();
        nlohmann::json laps = nlohmann::json::array();
        if (opt->json != "-") std::printf("QSS lap bound on the racing line (envelope at mu %.2f)\n", s.mu);
        for (const std::string& name : opt->qss_tracks) {
          const auto track = library.track(name);
          const auto line = library.racingLine(track, 0.5 * car.width_m + kRacingLineMargin_m);
          const QssResult q = lineLapBound(*line, track->isClosed(), full);
          const QssResult qs = lineLapBound(*line, track->isClosed(), *subset);
          laps.push_back({{"track", name},
                          {"line_length_m", q.length_m},
                          {"qss_lap_s", q.lap_s},
                          {"qss_lap_race_subset_s", qs.lap_s},
                          {"min_speed_kmh", 3.6 * q.min_speed_mps},
                          {"max_speed_kmh", 3.6 * q.max_speed_mps}});
          if (opt->json != "-")
            std::printf("  %-28s %7.0f m  %7.2f s (race runs' subset %.2f s), %.0f-%.0f km/h\n", name.c_str(),
                        q.length_m, q.lap_s, qs.lap_s, 3.6 * q.min_speed_mps, 3.6 * q.max_speed_mps);
        }
        j["qss_laps"] = laps;
      }
      if (!opt->gg_plot.empty()) {
        const std::string second = writeGgPlots(e, opt->gg_plot);
        if (opt->json != "-") std::printf("  plots: %s, %s\n", opt->gg_plot.c_str(), second.c_str());
      }
    }
    j["failures"] = r.failures;
    if (!opt->json.empty()) writeJsonOutput(opt->json, j);  // OutputError: exit 2 (main.cpp)
    // A figure the sheet could not measure is a failed run, not a number to trust: exit 1.
    for (const std::string& f : r.failures)
      std::fprintf(stderr, "esplab car-test: %s\n", f.c_str());
    exit_code = r.failures.empty() ? 0 : 1;
  });
}

}  // namespace game

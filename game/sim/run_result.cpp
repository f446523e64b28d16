#include "game/sim/run_result.h"

namespace game {

std::vector<std::string> telemetryColumns() {
  std::vector<std::string> c = {"time_s", "distance_m", "x_m", "y_m", "z_m", "heading_rad", "speed_kmh",
                                "vx_mps", "vy_mps", "ax_mps2", "ay_mps2", "yaw_rate_radps",
                                "body_slip_deg", "body_slip_est_deg", "steer_wheel_deg", "road_wheel_deg",
                                "throttle_driver", "brake_driver", "throttle_out", "gear", "engine_rpm"};
  const char* w[4] = {"fl", "fr", "rl", "rr"};
  for (const char* prefix : {"wheel_speed_radps_", "wheel_slip_", "wheel_load_n_", "brake_pressure_",
                             "brake_factor_", "active_brake_"})
    for (const char* wheel : w) c.push_back(std::string(prefix) + wheel);
  for (const char* n : {"abs_flags", "tcs_flags", "esp_flags", "yaw_rate_ref_radps", "speed_est_kmh", "mu_est",
                        "engine_torque_nm"})
    c.push_back(n);
  return c;
}

std::vector<double> telemetryRow(const TelemetrySample& s) {
  std::vector<double> r = {s.time_s, s.distance_m, s.x_m, s.y_m, s.z_m, s.heading_rad, s.speed_kmh,
                           s.vx_mps, s.vy_mps, s.ax_mps2, s.ay_mps2, s.yaw_rate_radps,
                           s.body_slip_deg, s.body_slip_est_deg, s.steer_wheel_deg, s.road_wheel_deg,
                           s.throttle_driver, s.brake_driver, s.throttle_out, double(s.gear), s.engine_rpm};
  for (const auto* a : {&s.wheel_speed_radps, &s.wheel_slip, &s.wheel_load_n, &s.brake_pressure,
                        &s.brake_factor, &s.active_brake})
    for (double v : *a) r.push_back(v);
  r.push_back(s.abs_flags);
  r.push_back(s.tcs_flags);
  r.push_back(s.esp_flags);
  r.push_back(s.yaw_rate_ref_radps);
  r.push_back(s.speed_est_kmh);
  r.push_back(s.mu_est);
  r.push_back(s.engine_torque_nm);
  return r;
}

nlohmann::json toJson(const RunResult& r) {
  nlohmann::json j;
  j["manoeuvre"] = r.manoeuvre;
  j["track"] = r.track;
  j["mode"] = r.mode;
  j["driver"] = r.driver;
  j["aggressiveness"] = r.aggressiveness;
  j["completed"] = r.completed;
  j["spun"] = r.spun;
  j["cones_hit"] = r.cones_hit;
  j["time_s"] = r.time_s;
  j["distance_m"] = r.distance_m;
  j["laps_s"] = r.laps_s;
  j["sectors_s"] = r.sectors_s;
  const RunMetrics& m = r.metrics;
  j["metrics"] = {{"lat_accel_max_mps2", m.lat_accel_max_mps2}, {"lat_accel_min_mps2", m.lat_accel_min_mps2},
                  {"yaw_rate_max_radps", m.yaw_rate_max_radps}, {"yaw_rate_min_radps", m.yaw_rate_min_radps},
                  {"steer_wheel_max_deg", m.steer_wheel_max_deg}, {"steer_wheel_min_deg", m.steer_wheel_min_deg},
                  {"road_wheel_max_deg", m.road_wheel_max_deg}, {"road_wheel_min_deg", m.road_wheel_min_deg},
                  {"body_slip_max_deg", m.body_slip_max_deg}, {"body_slip_min_deg", m.body_slip_min_deg},
                  {"speed_max_kmh", m.speed_max_kmh}, {"speed_min_kmh", m.speed_min_kmh},
                  {"long_accel_max_mps2", m.long_accel_max_mps2}, {"long_accel_min_mps2", m.long_accel_min_mps2}};
  for (auto it = r.results.begin(); it != r.results.end(); ++it) j[it.key()] = it.value();
  j["failure"] = r.failure;
  j["car_hash"] = r.car_hash;
  j["mode_hash"] = r.mode_hash;
  j["state_hash"] = std::to_string(r.state_hash);
  j["timing"] = {{"wall_s", r.wall_s}, {"setup_s", r.setup_s}, {"simulated_s", r.simulated_s},
                 {"realtime_factor", r.realtimeFactor()}};
  return j;
}

}  // namespace game

#include "game/report/telemetry_csv.h"

#include <charconv>
#include <filesystem>

#include "common/atomic_file.h"

namespace game {

std::string telemetryCsv(const std::vector<TelemetrySample>& samples) {
  std::string out;
  const auto cols = telemetryColumns();
  for (size_t i = 0; i < cols.size(); ++i) out += (i ? "," : "") + cols[i];
  out += '\n';
  char buf[40];
  for (const auto& s : samples) {
    const auto row = telemetryRow(s);
    for (size_t i = 0; i < row.size(); ++i) {
      if (i) out += ',';
      const auto r = std::to_chars(buf, buf + sizeof buf, row[i], std::chars_format::general, 9);
      out.append(buf, r.ptr);
    }
    out += '\n';
  }
  return out;
}

// ---- telemetry CSV -------------------------------------------------------------------------

TelemetrySample telemetryFromRow(const std::vector<double>& r) {
  // The inverse of telemetryRow (game/run_result.cpp); a round-trip test keeps them in step.
  TelemetrySample s;
  size_t i = 0;
  auto next = [&] { return i < r.size() ? r[i++] : 0.0; };
  s.time_s = next();
  s.distance_m = next();
  s.x_m = next();
  s.y_m = next();
  s.z_m = next();
  s.heading_rad = next();
  s.speed_kmh = next();
  s.vx_mps = next();
  s.vy_mps = next();
  s.ax_mps2 = next();
  s.ay_mps2 = next();
  s.yaw_rate_radps = next();
  s.body_slip_deg = next();
  s.body_slip_est_deg = next();
  s.steer_wheel_deg = next();
  s.road_wheel_deg = next();
  s.throttle_driver = next();
  s.brake_driver = next();
  s.throttle_out = next();
  s.gear = int(next());
  s.engine_rpm = next();
  for (auto* a : {&s.wheel_speed_radps, &s.wheel_slip, &s.wheel_load_n, &s.brake_pressure, &s.brake_factor,
                  &s.active_brake})
    for (double& v : *a) v = next();
  s.abs_flags = uint8_t(next());
  s.tcs_flags = uint8_t(next());
  s.esp_flags = uint8_t(next());
  s.yaw_rate_ref_radps = next();
  s.speed_est_kmh = next();
  s.mu_est = next();
  s.engine_torque_nm = next();
  return s;
}

bool parseTelemetryCsv(const std::string& text, std::vector<TelemetrySample>& telemetry) {
  telemetry.clear();
  const std::vector<std::string> cols = telemetryColumns();
  std::string expected;
  for (size_t i = 0; i < cols.size(); ++i) expected += (i ? "," : "") + cols[i];
  size_t pos = text.find('\n');
  if (pos == std::string::npos || text.compare(0, pos, expected) != 0) return false;
  ++pos;
  std::vector<double> row;
  while (pos < text.size()) {
    const size_t end = text.find('\n', pos);
    if (end == std::string::npos) return false;  // a row without its newline is truncated
    row.clear();
    const char* p = text.data() + pos;
    const char* e = text.data() + end;
    while (p <= e) {
      double v = 0;
      const auto res = std::from_chars(p, e, v);
      if (res.ec != std::errc()) return false;
      row.push_back(v);
      p = res.ptr + 1;  // past the comma (or the newline)
    }
    if (row.size() != cols.size()) return false;
    telemetry.push_back(telemetryFromRow(row));
    pos = end + 1;
  }
  return true;
}

std::string writeSeriesTelemetry(const std::string& main_csv, const RunResult& r) {
  if (r.series_telemetry.empty()) return "";
  const std::filesystem::path main(main_csv);
  const std::filesystem::path dir = main.parent_path() / (main.stem().string() + "-runs");
  for (size_t i = 0; i < r.series_telemetry.size(); ++i) {
    const std::string label = i < r.series_labels.size() ? r.series_labels[i] : "run-" + std::to_string(i + 1);
    esplab::writeFileAtomic((dir / (label + ".csv")).string(), telemetryCsv(r.series_telemetry[i]));
  }
  return dir.string();
}

}  // namespace game

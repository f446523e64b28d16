#include "game/telemetry_csv.h"

#include <charconv>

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

}  // namespace game

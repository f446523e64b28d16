#include "game/report/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <set>
#include <sstream>

#include "game/manoeuvres/manoeuvre.h"
#include "game/report/lap_book.h"

namespace game {
namespace {

using nlohmann::json;

// Keys of toJson(RunResult) that the table shows in its own rows (or not at all).
const std::set<std::string>& standardKeys() {
  static const std::set<std::string> keys = {
      "id",         "label",    "manoeuvre", "track",    "mode",      "driver",    "aggressiveness",
      "completed",  "spun",     "cones_hit", "time_s",   "distance_m", "laps_s",   "sectors_s",
      "metrics",    "failure",  "car_hash",  "mode_hash", "state_hash", "timing"};
  return keys;
}

struct MetricRow {
  const char* key;
  const char* label;
  int decimals;
};

// The thesis's ten rows (tables 2.3-2.6), plus the road-wheel angle and longitudinal
// acceleration that esplab also measures.
const std::vector<MetricRow>& metricRows() {
  static const std::vector<MetricRow> rows = {
      {"lat_accel_max_mps2", "Max lateral acceleration [m/s2]", 2},
      {"lat_accel_min_mps2", "Min lateral acceleration [m/s2]", 2},
      {"yaw_rate_max_radps", "Max yaw rate [rad/s]", 2},
      {"yaw_rate_min_radps", "Min yaw rate [rad/s]", 2},
      {"steer_wheel_max_deg", "Max steering wheel angle [deg]", 0},
      {"steer_wheel_min_deg", "Min steering wheel angle [deg]", 0},
      {"road_wheel_max_deg", "Max road wheel angle [deg]", 1},
      {"road_wheel_min_deg", "Min road wheel angle [deg]", 1},
      {"body_slip_max_deg", "Max body slip [deg]", 1},
      {"body_slip_min_deg", "Min body slip [deg]", 1},
      {"speed_max_kmh", "Max speed [km/h]", 0},
      {"speed_min_kmh", "Min speed [km/h]", 0},
      {"long_accel_max_mps2", "Max longitudinal acceleration [m/s2]", 2},
      {"long_accel_min_mps2", "Min longitudinal acceleration [m/s2]", 2},
  };
  return rows;
}

std::string yesNo(bool b) { return b ? "yes" : "no"; }

int decimalsForKey(const std::string& key) {
  auto ends = [&](const char* s) {
    const std::string suf(s);
    return key.size() >= suf.size() && key.compare(key.size() - suf.size(), suf.size(), suf) == 0;
  };
  if (ends("_s")) return 3;
  if (ends("_kmh") || ends("_deg") || ends("_pct")) return 1;
  return 2;
}

std::string scalarText(const json& v, const std::string& key) {
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  if (v.is_number()) return formatNumber(v.get<double>(), decimalsForKey(key));
  if (v.is_string()) return v.get<std::string>().empty() ? "(empty)" : v.get<std::string>();
  if (v.is_null()) return "null";
  if (v.is_array()) {
    bool numbers = std::all_of(v.begin(), v.end(), [](const json& e) { return e.is_number(); });
    if (numbers && v.size() <= 8) {
      std::string s;
      for (const json& e : v) s += (s.empty() ? "" : " / ") + formatNumber(e.get<double>(), decimalsForKey(key));
      return s.empty() ? "none" : s;
    }
    return std::to_string(v.size()) + " entries (results.json)";
  }
  return "object (results.json)";
}

// Manoeuvre-specific results, flattened one level ("fmvss126.pass").
void flatten(const json& result, std::vector<std::pair<std::string, json>>& out) {
  for (auto it = result.begin(); it != result.end(); ++it) {
    if (standardKeys().count(it.key())) continue;
    if (it.value().is_object()) {
      for (auto sub = it.value().begin(); sub != it.value().end(); ++sub)
        out.emplace_back(it.key() + "." + sub.key(), sub.value());
    } else {
      out.emplace_back(it.key(), it.value());
    }
  }
}

std::string htmlEscape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) {
    if (c == '"') o += '"';
    o += c;
  }
  return o + "\"";
}

// UTF-8 aware display width (tables contain "μ", "°" and "—").
size_t displayWidth(const std::string& s) {
  size_t n = 0;
  for (unsigned char c : s)
    if ((c & 0xC0) != 0x80) ++n;
  return n;
}

std::string padRight(const std::string& s, size_t w) {
  const size_t d = displayWidth(s);
  return d >= w ? s : s + std::string(w - d, ' ');
}

std::string padLeft(const std::string& s, size_t w) {
  const size_t d = displayWidth(s);
  return d >= w ? s : std::string(w - d, ' ') + s;
}

double numberOr(const json& j, const char* key, double fallback) {
  return j.contains(key) && j[key].is_number() ? j[key].get<double>() : fallback;
}

}  // namespace

std::string formatNumber(double v, int decimals) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string s = buf;
  // "-0.00" is noise around zero, not a negative value.
  if (s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}

std::string humanLabel(const std::string& key) {
  static const std::vector<std::pair<std::string, std::string>> units = {
      {"_mps2", "m/s2"}, {"_radps", "rad/s"}, {"_mps", "m/s"}, {"_kmh", "km/h"}, {"_deg", "deg"},
      {"_rad", "rad"},   {"_pct", "%"},       {"_nm", "N m"}, {"_hz", "Hz"},    {"_rpm", "rpm"},
      {"_m", "m"},       {"_s", "s"},         {"_n", "N"}};
  std::string base = key, unit;
  for (const auto& [suffix, u] : units) {
    if (base.size() > suffix.size() && base.compare(base.size() - suffix.size(), suffix.size(), suffix) == 0) {
      base.erase(base.size() - suffix.size());
      unit = u;
      break;
    }
  }
  std::replace(base.begin(), base.end(), '_', ' ');
  return unit.empty() ? base : base + " [" + unit + "]";
}

Table manoeuvreTable(const std::string& manoeuvre, const std::vector<const RunRecord*>& runs) {
  Table t;
  t.title = "esplab: " + manoeuvre;
  if (!runs.empty()) {
    const json& first = runs.front()->result;
    t.note = "track " + first.value("track", std::string("?"));
  }
  for (const RunRecord* r : runs) {
    t.columns.push_back(r->spec.label);
    t.failed.push_back(!r->ok());
  }
  auto addRow = [&](const std::string& label, const std::function<std::string(const RunRecord&)>& cell) {
    t.row_labels.push_back(label);
    std::vector<std::string> row;
    for (const RunRecord* r : runs) row.push_back(cell(*r));
    t.cells.push_back(std::move(row));
  };
  // A run that never produced numbers (it threw: no metrics object) has only its reason to show.
  auto hasNumbers = [](const RunRecord& r) { return r.result.contains("metrics"); };

  addRow("Result", [](const RunRecord& r) {
    if (!r.ok()) return "FAILED: " + r.failure();
    std::string s = "completed";
    if (r.result.value("spun", false)) s += ", spun";
    return s;
  });
  addRow("Mode", [](const RunRecord& r) {
    const std::string m = r.result.value("mode", r.spec.settings.mode);
    return m.empty() ? std::string("manoeuvre default") : m;
  });
  const ManoeuvreInfo& info = findManoeuvre(manoeuvre);
  if (!info.compare.gears.empty())
    addRow("Gear [N, 1-6]", [](const RunRecord& r) {
      const int g = r.spec.settings.gear;
      return g == 0 ? std::string("N") : g == -2 ? std::string("default") : std::to_string(g);
    });
  if (!info.compare.tcs_slips_pct.empty())
    addRow("TCS slip target [%]", [](const RunRecord& r) {
      return r.spec.settings.tcs_slip_pct > 0 ? formatNumber(r.spec.settings.tcs_slip_pct, 0)
                                              : std::string("mode's own / off");
    });
  addRow("Driver", [](const RunRecord& r) {
    const std::string d = r.result.value("driver", std::string());
    return (d.empty() ? std::string("manoeuvre default") : d) + " " +
           formatNumber(numberOr(r.result, "aggressiveness", r.spec.settings.aggressiveness), 2);
  });
  addRow("Spun", [&](const RunRecord& r) { return hasNumbers(r) ? yesNo(r.result.value("spun", false)) : "failed"; });
  addRow("Cones hit", [&](const RunRecord& r) {
    return hasNumbers(r) ? std::to_string(r.result.value("cones_hit", 0)) : std::string("failed");
  });
  addRow("Time [s]", [&](const RunRecord& r) {
    return hasNumbers(r) ? formatNumber(numberOr(r.result, "time_s", 0), 2) : std::string("failed");
  });
  addRow("Distance [m]", [&](const RunRecord& r) {
    return hasNumbers(r) ? formatNumber(numberOr(r.result, "distance_m", 0), 1) : std::string("failed");
  });

  // Laps (race): every lap and the best one.
  size_t max_laps = 0;
  for (const RunRecord* r : runs)
    if (r->result.contains("laps_s")) max_laps = std::max(max_laps, r->result["laps_s"].size());
  for (size_t i = 0; i < max_laps; ++i)
    addRow("Lap " + std::to_string(i + 1) + " [m:s]", [&, i](const RunRecord& r) {
      if (!hasNumbers(r)) return std::string("failed");
      const json& laps = r.result["laps_s"];
      if (i < laps.size()) return formatLapTime(laps[i].get<double>());
      return std::string(r.ok() ? "not driven" : "not reached");
    });
  if (max_laps > 1)
    addRow("Best lap [m:s]", [&](const RunRecord& r) {
      if (!hasNumbers(r)) return std::string("failed");
      const json& laps = r.result["laps_s"];
      if (laps.empty()) return std::string("no lap");
      double best = laps[0].get<double>();
      for (const json& l : laps) best = std::min(best, l.get<double>());
      return formatLapTime(best);
    });

  // Manoeuvre-specific results (stopping distance, t_0_100_s, fmvss126 …), in key order.
  std::vector<std::string> extra_keys;
  for (const RunRecord* r : runs) {
    std::vector<std::pair<std::string, json>> flat;
    flatten(r->result, flat);
    for (const auto& kv : flat)
      if (std::find(extra_keys.begin(), extra_keys.end(), kv.first) == extra_keys.end()) extra_keys.push_back(kv.first);
  }
  for (const std::string& key : extra_keys) {
    addRow(humanLabel(key), [&, key](const RunRecord& r) {
      if (!hasNumbers(r)) return std::string("failed");
      std::vector<std::pair<std::string, json>> flat;
      flatten(r.result, flat);
      for (const auto& kv : flat)
        if (kv.first == key) return scalarText(kv.second, key);
      return std::string("not reported");
    });
  }
  for (const MetricRow& m : metricRows()) {
    const std::string key = m.key;
    const int decimals = m.decimals;
    addRow(m.label, [&, key, decimals](const RunRecord& r) {
      if (!hasNumbers(r)) return std::string("failed");
      const json& metrics = r.result["metrics"];
      if (!metrics.contains(key)) return std::string("not reported");
      return formatNumber(metrics[key].get<double>(), decimals);
    });
  }
  return t;
}

Table thesisTable(const ThesisTable& th) {
  Table t;
  t.title = "thesis table " + th.number;
  t.note = std::string(kThesisTableLabel);
  t.columns = th.columns;
  t.failed.assign(th.columns.size(), false);
  for (const ThesisRow& row : th.rows) {
    t.row_labels.push_back(row.label);
    std::vector<std::string> cells;
    for (double v : row.values) {
      if (row.label.rfind("Gear", 0) == 0) {
        cells.push_back(v == 0 ? "N" : formatNumber(v, 0));
      } else if (row.lap_time) {
        cells.push_back(formatLapTime(v));
      } else {
        cells.push_back(formatNumber(v, row.decimals));
      }
    }
    t.cells.push_back(std::move(cells));
  }
  return t;
}

std::string textTable(const Table& t) {
  size_t label_w = 0;
  for (const std::string& l : t.row_labels) label_w = std::max(label_w, displayWidth(l));
  std::vector<size_t> w(t.columns.size(), 0);
  for (size_t c = 0; c < t.columns.size(); ++c) {
    w[c] = std::min<size_t>(displayWidth(t.columns[c]), 40);
    for (const auto& row : t.cells) w[c] = std::max(w[c], std::min<size_t>(displayWidth(row[c]), 40));
  }
  auto clip = [](const std::string& s) {
    // Long failure reasons are shown whole in the HTML and results.json; the console gets 40 chars.
    if (displayWidth(s) <= 40) return s;
    std::string o;
    size_t n = 0;
    for (size_t i = 0; i < s.size() && n < 39; ++i) {
      o += s[i];
      if ((static_cast<unsigned char>(s[i]) & 0xC0) != 0x80) ++n;
    }
    while (!o.empty() && (static_cast<unsigned char>(o.back()) & 0xC0) == 0x80) o.pop_back();
    return o + "~";
  };
  std::ostringstream os;
  os << t.title << (t.note.empty() ? "" : " (" + t.note + ")") << "\n";
  std::string header = padRight("", label_w);
  for (size_t c = 0; c < t.columns.size(); ++c) header += "  " + padLeft(clip(t.columns[c]), w[c]);
  os << header << "\n";
  size_t total = displayWidth(header);
  os << std::string(total, '-') << "\n";
  for (size_t r = 0; r < t.row_labels.size(); ++r) {
    std::string line = padRight(t.row_labels[r], label_w);
    for (size_t c = 0; c < t.columns.size(); ++c) line += "  " + padLeft(clip(t.cells[r][c]), w[c]);
    os << line << "\n";
  }
  return os.str();
}

std::string besideText(const std::string& left, const std::string& right, size_t width) {
  auto lines = [](const std::string& s) {
    std::vector<std::string> v;
    std::istringstream is(s);
    for (std::string l; std::getline(is, l);) v.push_back(l);
    return v;
  };
  const std::vector<std::string> a = lines(left), b = lines(right);
  size_t wa = 0, wb = 0;
  for (const auto& l : a) wa = std::max(wa, displayWidth(l));
  for (const auto& l : b) wb = std::max(wb, displayWidth(l));
  if (wa + 4 + wb > width) return left + "\n" + right;
  std::string out;
  for (size_t i = 0; i < std::max(a.size(), b.size()); ++i) {
    std::string line = padRight(i < a.size() ? a[i] : "", wa) + "  |  " + (i < b.size() ? b[i] : "");
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out += line + "\n";
  }
  return out;
}

std::string htmlTable(const Table& t) {
  std::ostringstream os;
  os << "<table><caption>" << htmlEscape(t.title);
  if (!t.note.empty()) os << "<br><small>" << htmlEscape(t.note) << "</small>";
  os << "</caption>\n<tr><th></th>";
  for (size_t c = 0; c < t.columns.size(); ++c)
    os << "<th" << (t.failed[c] ? " class=\"failed\"" : "") << ">" << htmlEscape(t.columns[c]) << "</th>";
  os << "</tr>\n";
  for (size_t r = 0; r < t.row_labels.size(); ++r) {
    os << "<tr><th class=\"row\">" << htmlEscape(t.row_labels[r]) << "</th>";
    for (size_t c = 0; c < t.columns.size(); ++c)
      os << "<td" << (t.failed[c] ? " class=\"failed\"" : "") << ">" << htmlEscape(t.cells[r][c]) << "</td>";
    os << "</tr>\n";
  }
  os << "</table>\n";
  return os.str();
}

std::string resultsCsv(const std::vector<RunRecord>& records) {
  std::vector<std::string> extra_keys;
  for (const RunRecord& r : records) {
    std::vector<std::pair<std::string, json>> flat;
    flatten(r.result, flat);
    for (const auto& kv : flat)
      if (std::find(extra_keys.begin(), extra_keys.end(), kv.first) == extra_keys.end())
        extra_keys.push_back(kv.first);
  }
  std::ostringstream os;
  os << "id,label,manoeuvre,track,mode,driver,aggressiveness,gear,tcs_slip_pct,completed,spun,cones_hit,"
        "time_s,distance_m,laps_s,best_lap_s";
  for (const MetricRow& m : metricRows()) os << "," << m.key;
  for (const std::string& k : extra_keys) os << "," << csvField(k);
  os << ",failure\n";
  auto num = [](double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.10g", v);
    return std::string(buf);
  };
  for (const RunRecord& r : records) {
    const json& j = r.result;
    std::string laps, best;
    if (j.contains("laps_s") && !j["laps_s"].empty()) {
      double b = j["laps_s"][0].get<double>();
      for (const json& l : j["laps_s"]) {
        laps += (laps.empty() ? "" : ";") + num(l.get<double>());
        b = std::min(b, l.get<double>());
      }
      best = num(b);
    }
    os << csvField(r.spec.id) << "," << csvField(r.spec.label) << "," << csvField(j.value("manoeuvre", r.spec.settings.manoeuvre))
       << "," << csvField(j.value("track", std::string())) << "," << csvField(j.value("mode", r.spec.settings.mode))
       << "," << csvField(j.value("driver", std::string())) << "," << num(numberOr(j, "aggressiveness", r.spec.settings.aggressiveness))
       << "," << r.spec.settings.gear << "," << num(r.spec.settings.tcs_slip_pct) << "," << (r.ok() ? 1 : 0)
       << "," << (j.value("spun", false) ? 1 : 0) << "," << j.value("cones_hit", 0) << "," << num(numberOr(j, "time_s", 0))
       << "," << num(numberOr(j, "distance_m", 0)) << "," << laps << "," << best;
    for (const MetricRow& m : metricRows()) {
      os << ",";
      if (j.contains("metrics") && j["metrics"].contains(m.key)) os << num(j["metrics"][m.key].get<double>());
    }
    std::vector<std::pair<std::string, json>> flat;
    flatten(j, flat);
    for (const std::string& k : extra_keys) {
      os << ",";
      for (const auto& kv : flat)
        if (kv.first == k) {
          const json& v = kv.second;
          if (v.is_number()) os << num(v.get<double>());
          else if (v.is_boolean()) os << (v.get<bool>() ? 1 : 0);
          else if (v.is_string()) os << csvField(v.get<std::string>());
          else os << csvField(v.dump());
        }
    }
    os << "," << csvField(r.failure()) << "\n";
  }
  return os.str();
}

std::string reportHtml(const std::vector<RunRecord>& records, const std::vector<PlotRef>& plots,
                       const CompareSummary& summary, const std::string& timing_note,
                       const std::vector<VideoRef>& videos) {
  std::ostringstream os;
  os << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
        "<title>esplab compare</title>\n<style>\n"
        "body{font-family:sans-serif;margin:1.5em;max-width:1800px}\n"
        "table{border-collapse:collapse;margin:0 1.5em 1em 0;font-size:13px}\n"
        "caption{text-align:left;font-weight:bold;padding:4px 0}\n"
        "th,td{border:1px solid #ccc;padding:3px 7px}td{text-align:right}\n"
        "th.row{text-align:left;font-weight:normal;background:#f5f5f5}\n"
        ".failed{background:#fde0e0}\n.tables{display:flex;flex-wrap:wrap;align-items:flex-start}\n"
        ".thesis table{color:#555}\n.thesis caption{font-weight:normal;font-style:italic}\n"
        ".plots{display:flex;flex-wrap:wrap}\n.plots figure{margin:0 1em 1em 0}\n"
        ".plots img{width:560px;border:1px solid #ddd}\nfigcaption{font-size:12px}\n"
     << (videos.empty() ? "" : ".plots video{width:1120px;max-width:100%;border:1px solid #ddd}\n")
     << "</style></head><body>\n";
  os << "<h1>esplab compare: what each ESP mode does to a 997</h1>\n";
  os << "<p>Porsche 997 Carrera S, esplab " << ESPLAB_VERSION << ". " << summary.runs << " runs ("
     << summary.failed << " failed). " << htmlEscape(timing_note) << "</p>\n";
  os << "<p>Each table has the shape of the thesis's tables 2.1&ndash;2.6 (rows are metrics, columns are runs). "
        "Beside it, in grey: <em>"
     << htmlEscape(kThesisTableLabel)
     << "</em>. Files: <a href=\"results.json\">results.json</a>, <a href=\"results.csv\">results.csv</a>, "
        "<a href=\"timing.json\">timing.json</a>.</p>\n";
  os << "<ul>\n";
  for (const ManoeuvreInfo& info : manoeuvreList())
    for (const RunRecord& r : records)
      if (r.spec.settings.manoeuvre == info.name) {
        os << "<li><a href=\"#" << info.name << "\">" << info.name << "</a></li>\n";
        break;
      }
  os << "</ul>\n";
  for (const ManoeuvreInfo& info : manoeuvreList()) {
    const std::string& m = info.name;
    std::vector<const RunRecord*> runs;
    for (const RunRecord& r : records)
      if (r.spec.settings.manoeuvre == m) runs.push_back(&r);
    if (runs.empty()) continue;
    os << "<h2 id=\"" << m << "\">" << m << "</h2>\n<div class=\"tables\">\n"
       << htmlTable(manoeuvreTable(m, runs));
    if (const ThesisTable* th = thesisTableFor(m))
      os << "<div class=\"thesis\">" << htmlTable(thesisTable(*th)) << "<small>" << htmlEscape(th->caption)
         << "</small></div>\n";
    os << "</div>\n<div class=\"plots\">\n";
    // The video first, the width of two plots, beside them: what the plots draw as lines, seen.
    for (const VideoRef& v : videos) {
      if (v.manoeuvre != m) continue;
      if (v.stem.empty()) {
        os << "<p class=\"failed\">No video of " << htmlEscape(m) << ": " << htmlEscape(v.error) << "</p>\n";
        continue;
      }
      const std::string stem = htmlEscape(v.stem);
      os << "<figure class=\"video\"><video controls muted loop playsinline preload=\"metadata\" poster=\"" << stem
         << ".png\"><source src=\"" << stem << ".mp4\" type=\"video/mp4\"><a href=\"" << stem << ".mp4\">" << stem
         << ".mp4</a></video><figcaption>" << htmlEscape(v.caption) << "</figcaption></figure>\n";
    }
    for (const PlotRef& p : plots)
      if (p.manoeuvre == m)
        os << "<figure><a href=\"" << htmlEscape(p.stem) << ".svg\"><img src=\"" << htmlEscape(p.stem)
           << ".png\" alt=\"" << htmlEscape(p.caption) << "\"></a><figcaption>" << htmlEscape(p.caption)
           << "</figcaption></figure>\n";
    os << "</div>\n<p>Per run:";
    for (const RunRecord* r : runs) {
      os << "<br>" << htmlEscape(r->spec.label) << ": <a href=\"runs/" << r->spec.id << ".json\">json</a>";
      if (!r->telemetry.empty())
        os << ", <a href=\"telemetry/" << r->spec.id << ".csv\">telemetry</a>, <a href=\"mat/" << r->spec.id
           << ".mat\">mat</a>";
      if (!r->ok()) os << " <span class=\"failed\">FAILED: " << htmlEscape(r->failure()) << "</span>";
    }
    os << "</p>\n";
  }
  os << "</body></html>\n";
  return os.str();
}

}  // namespace game

// Tune spec JSON: game::tune::parseTuneSpec against a fixed catalogue (the fuzz build has no
// simulation, so no registry: the catalogue below stands in for it with the manoeuvres and
// metrics the seed specs use), then every accepted spec's parameters set on its base mode at
// both bounds: an accepted spec must name keys and bounds the mode loader takes. LoadError is
// the expected rejection.
#include <string>

#include "common/load_error.h"
#include "esp/mode.h"
#include "fuzz/fuzz_util.h"
#include "game/tune/spec.h"

namespace fuzz {
namespace {

const game::tune::SpecCatalogue& fixtureCatalogue() {
  static const game::tune::SpecCatalogue c = [] {
    const std::vector<std::string> common = {"time_s", "spun", "completed", "cones_hit", "body_slip_abs_max_deg"};
    auto with = [&](std::vector<std::string> own) {
      own.insert(own.end(), common.begin(), common.end());
      return own;
    };
    game::tune::SpecCatalogue cat;
    cat.manoeuvres = {
        {"brake", with({"stopping_distance_m", "distance_ratio", "max_lock_duration_s"}), true, false, false, {}},
        {"accel", with({"t_0_100_s"}), false, false, false, {}},
        {"lane-change", with({"pass"}), false, false, true, {"max_pass_speed_kmh"}},
        {"slalom", with({"pass", "cones_passed"}), false, false, true, {"max_pass_speed_kmh"}},
        {"race", with({"lap_time_s"}), false, true, false, {}},
        {"split-mu", with({"distance_ratio", "yaw_deviation_deg"}), true, false, false, {}},
        {"fmvss126", with({"pass"}), false, false, false, {}},
    };
    return cat;
  }();
  return c;
}

}  // namespace

Outcome tuneSpec(std::string_view input) {
  game::tune::TuneSpec spec;
  try {
    spec = game::tune::parseTuneSpec(input, "fuzz-tune.json", fixtureCatalogue());
  } catch (const esplab::LoadError&) {
    return Outcome::kRejected;
  }
  for (const auto& p : spec.parameters) {
    requireFinite(p.lower + p.upper, "a tune parameter bound");
    for (double v : {p.lower, p.upper}) {
      // A bound inside the key's own range may still break a rule between keys: that is the
      // candidate's failure (LoadError), never another exception.
      try {
        (void)esp::withModeValues(spec.base, {{p.key, v}}, "fuzz-tune.json");
      } catch (const esplab::LoadError& e) {
        if (e.reason().find("out of range") != std::string::npos) {
          std::fprintf(stderr, "fuzz: an accepted spec's bound is outside the mode file's range: %s\n", e.what());
          std::abort();
        }
      }
    }
  }
  return Outcome::kAccepted;
}

}  // namespace fuzz

#ifndef ESPLAB_FUZZ_NO_MAIN
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  fuzz::tuneSpec(fuzz::text(data, size));
  return 0;
}
#endif

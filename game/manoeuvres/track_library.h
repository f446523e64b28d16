#pragma once
// The tracks and racing lines a process has built, shared by all its runs. A track is immutable
// once built and building one takes up to a few hundred ms (the race track), so every run asks
// the library, which builds each (track, μ override) once. Thread-safe: compare's workers share
// one library. Passed explicitly (no function-level statics), so a test can start from an empty
// library and cover the track build.
#include <array>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "game/manoeuvres/qss_lap.h"
#include "physics/car_settings.h"
#include "tracks/track.h"

namespace game {

class TrackLibrary {
 public:
  using Line = std::vector<tracks::LinePoint>;

  // A built-in track name, a track .json or a circuit .csv (tracks::loadTrack), with the μ of
  // every surface set to `mu_override` when it is > 0. Throws esplab::LoadError for a bad file.
  std::shared_ptr<const tracks::Track> track(const std::string& name_or_path, double mu_override = 0);

  // The FMVSS 126 test pad: a flat square of side `size_m` [m] of one surface with peak μ `mu`,
  // the start `run_up_m` [m] in from its west edge heading east. Built once per (size, μ, run-up).
  std::shared_ptr<const tracks::Track> testPad(double size_m, double mu, double run_up_m);

  // The minimum-curvature racing line of a closed track for a car whose centre keeps
  // `keep_in_m` [m] from the road edges; a track file's own racing line wins; an open track's
  // line is its centre line.
  std::shared_ptr<const Line> racingLine(const std::shared_ptr<const tracks::Track>& track, double keep_in_m);

  // The g-g-v envelope a race run's lap bound (qss_lap_s) uses, measured by simulation on a flat
  // pad of peak μ `mu` with lapBoundGgSettings (game/manoeuvres/gg_envelope.h), once per
  // (car_key, μ): `car_key` names the car's content (its file hash). Concurrent first requests
  // wait for one measurement.
  std::shared_ptr<const Envelope> lapBoundEnvelope(const physics::CarSettings& car, const std::string& car_key,
                                                   double mu);

 private:
  std::mutex mutex_;
  std::map<std::pair<std::string, double>, std::shared_ptr<const tracks::Track>> tracks_;
  std::map<std::array<double, 3>, std::shared_ptr<const tracks::Track>> pads_;
  // Keyed by the track object; each entry keeps its track alive, so the address stays unique.
  struct LineEntry {
    std::shared_ptr<const tracks::Track> track;
    std::shared_ptr<const Line> line;
  };
  std::map<std::pair<const tracks::Track*, double>, LineEntry> lines_;
  std::mutex envelope_mutex_;  // held through a measurement (≈ 1 s), apart from mutex_
  std::map<std::pair<std::string, double>, std::shared_ptr<const Envelope>> envelopes_;
};

}  // namespace game

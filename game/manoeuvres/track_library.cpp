#include "game/manoeuvres/track_library.h"

#include "game/manoeuvres/gg_envelope.h"
#include "tracks/line_optimiser.h"
#include "tracks/track_loader.h"

namespace game {

std::shared_ptr<const tracks::Track> TrackLibrary::track(const std::string& name_or_path, double mu_override) {
  const auto key = std::make_pair(name_or_path, mu_override > 0 ? mu_override : 0.0);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = tracks_.find(key);
    if (it != tracks_.end()) return it->second;
  }
  // Built outside the lock: two workers asking for different tracks build them in parallel. If
  // two ask for the same one at once, both build it and the first one stored wins (same bytes).
  auto t = std::make_shared<tracks::Track>(tracks::loadTrack(name_or_path));
  if (mu_override > 0)
    for (auto& info : t->surface_info_) info.mu = mu_override;
  std::lock_guard<std::mutex> lock(mutex_);
  return tracks_.emplace(key, std::move(t)).first->second;
}

std::shared_ptr<const tracks::Track> TrackLibrary::testPad(double size_m, double mu, double run_up_m) {
  const std::array<double, 3> key{size_m, mu, run_up_m};
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = pads_.find(key);
  if (it != pads_.end()) return it->second;
  auto t = std::make_shared<tracks::Track>(tracks::Track::flat(size_m, mu, 1.0));
  t->name_ = "fmvss-pad";
  t->description_ = "flat test pad for FMVSS 126";
  t->start_pose_ = tracks::StartPose{-0.5 * size_m + run_up_m, 0, 0, 0};
  return pads_.emplace(key, std::move(t)).first->second;
}

std::shared_ptr<const TrackLibrary::Line> TrackLibrary::racingLine(const std::shared_ptr<const tracks::Track>& track,
                                                                   double keep_in_m) {
  const auto key = std::make_pair(track.get(), keep_in_m);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = lines_.find(key);
    if (it != lines_.end()) return it->second.line;
  }
  auto line = std::make_shared<const Line>(!track->racingLine().empty() ? track->racingLine()
                                           : track->isClosed()          ? tracks::computeRacingLine(*track, keep_in_m)
                                                                        : track->centreLine());
  std::lock_guard<std::mutex> lock(mutex_);
  return lines_.emplace(key, LineEntry{track, std::move(line)}).first->second.line;
}

std::shared_ptr<const Envelope> TrackLibrary::lapBoundEnvelope(const physics::CarSettings& car,
                                                               const std::string& car_key, double mu) {
  std::lock_guard<std::mutex> lock(envelope_mutex_);
  const auto key = std::make_pair(car_key, mu);
  auto it = envelopes_.find(key);
  if (it != envelopes_.end()) return it->second;
  auto e = std::make_shared<const Envelope>(measureGgEnvelope(car, lapBoundGgSettings(mu)).envelope());
  return envelopes_.emplace(key, std::move(e)).first->second;
}

}  // namespace game

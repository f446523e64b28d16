#pragma once
// Fast projection of a ground point onto a track's centre line: distance along the line s,
// lateral offset (+ left of the direction of travel) and the nearest sample index. Used by lap
// timing, cut detection and drivers. A uniform grid of segment buckets makes a query without a
// hint cost a few dozen segment tests; with a hint (the previous answer's index) it is a short
// local walk, which also keeps the answer on the right part of a track that passes close to
// itself.
#include <vector>

#include "tracks/track.h"

namespace tracks {

struct Projection {
  double s_m = 0;         // distance along the centre line of the foot point [m]
  double offset_m = 0;    // signed lateral offset, + left [m]
  double distance_m = 0;  // unsigned distance to the centre line [m]
  int index = 0;          // index of the centre-line sample starting the nearest segment
  double width_left_m = 0, width_right_m = 0;  // road half widths at the foot point [m]
  double z_m = 0;                              // road height of the centre line there [m]
  double heading_rad = 0;                      // centre-line tangent there [rad]
};

class TrackProjector {
 public:
  // The line must outlive the projector. `closed`: s wraps at the last sample.
  TrackProjector(const std::vector<LinePoint>& line, bool closed);
  explicit TrackProjector(const Track& track)
      : TrackProjector(track.centreLine(), track.isClosed()) {}

  // Nearest point of the centre line to (x, y). `hint` < 0: global search.
  Projection project(double x, double y, int hint = -1) const;
  // Interpolated centre-line sample at distance s (wrapped on a closed line, clamped otherwise).
  LinePoint pointAt(double s) const;
  double length_m() const { return line_.empty() ? 0 : line_.back().s_m; }

 private:
  struct Candidate {
    double dist2 = 1e300;
    int seg = -1;
    double t = 0;
  };
  void testSegment(int seg, double x, double y, Candidate& best) const;
  Projection finish(const Candidate& c, double x, double y) const;

  const std::vector<LinePoint>& line_;
  bool closed_;
  int segments_ = 0;
  double cell_m_ = 8, min_x_ = 0, min_y_ = 0;
  int nx_ = 1, ny_ = 1;
  std::vector<int> bucket_start_;  // CSR layout: segments of bucket b at [start[b], start[b+1])
  std::vector<int> bucket_segments_;
};

}  // namespace tracks

#pragma once
// Turns a TrackSpec's centre-line description (elements or points) into a densely sampled
// centre line: positions, s, heading, curvature, half widths and road height (elevation
// profile, no roughness). A closed line ends with a copy of its first point at s = length.
#include <vector>

#include "tracks/track.h"
#include "tracks/track_spec.h"

namespace tracks {

// Throws esplab::LoadError (file and key path or line) if the description cannot be built:
// a loop that does not close, a self-crossing loop, stretch straights that cannot close it.
std::vector<LinePoint> buildCentreLine(const TrackSpec& spec);

// Longest centre line buildCentreLine accepts [m]: the longest real circuit (Nordschleife) is
// 20.8 km; a longer line is a typo that would otherwise sample millions of points.
constexpr double kMaxCentreLineLength_m = 50000;
// Shortest centre line accepted [m]: twice the length of a car (4.4 m for the 997), so a car fits
// on the road with room to move; anything shorter is a typo (a 3 m straight), not a test track.
constexpr double kMinCentreLineLength_m = 10;

// True if the polyline through `pts` (closed: including the segment back to the first point)
// crosses itself; `a`, `b` receive the indices of the first points of two crossing segments.
bool polylineCrossesItself(const std::vector<std::array<double, 2>>& pts, bool closed, int* a,
                           int* b);

// Height of the elevation profile at s [m] (smooth cubic through the points; periodic with
// period `length_m` when `closed`). Empty profile: 0.
double elevationAt(const std::vector<ElevationPoint>& profile, double s, bool closed,
                   double length_m);

}  // namespace tracks

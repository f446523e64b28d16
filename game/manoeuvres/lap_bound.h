#pragma once
// The QSS lap bound (game/manoeuvres/qss_lap.h) of a track's line: a racing line or centre
// line as the track library gives it, with the grade from its heights.
#include <vector>

#include "game/manoeuvres/qss_lap.h"
#include "tracks/track.h"

namespace game {

// The race manoeuvre's racing line keeps the car's body this far from the road edges [m]: its
// centre keeps half the car's width more (TrackLibrary::racingLine's keep_in).
inline constexpr double kRacingLineMargin_m = 1.0;

// The line as the solver takes it: arc length, curvature, and grade dz/ds from the heights of
// the neighbouring points (central difference; one-sided at an open line's ends).
std::vector<QssLinePoint> qssLine(const std::vector<tracks::LinePoint>& line, bool closed);

// The bound along `line` (closed: one lap from the first point back to it). Throws
// std::invalid_argument for a line of fewer than two points.
QssResult lineLapBound(const std::vector<tracks::LinePoint>& line, bool closed, const Envelope& envelope);

}  // namespace game

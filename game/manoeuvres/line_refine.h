#pragma once
// An optional refinement of a racing line for the QSS bound (not the driven line: the driver
// and its golden hashes keep the minimum-curvature line). The line is moved sideways by smooth
// bumps (raised cosines 2 × `bump_spacing_m` wide, one every `bump_spacing_m`) within the
// corridor, and each bump's height is searched coordinate-wise to lower the QSS lap time:
// where the car is slow it keeps curvature low, where it is fast it shortens the path. No
// Bullet; the envelope is the measured one.
#include <vector>

#include "game/manoeuvres/qss_lap.h"
#include "tracks/track.h"

namespace game {

struct LineRefineSettings {
  double bump_spacing_m = 15;  // distance between bump centres along the line [m], > 2 × point spacing
  double keep_in_m = 0;        // the line's own edge distances minus this are the corridor [m], >= 0
  double step_m = 0.4;         // first trial move of a bump [m], halved each sweep without gain
  int sweeps = 6;              // passes over all bumps [-]
};

struct LineRefineResult {
  std::vector<tracks::LinePoint> line;  // the refined line (curvature recomputed)
  double qss_lap_s = 0;                 // its bound [s]
  double start_qss_lap_s = 0;           // the input line's bound with recomputed curvature [s]
  int solves = 0;                       // QSS solves spent [-]
};

// Curvature of a closed polyline by the three-point formula, smoothed with (1,2,1)/4 passes.
std::vector<double> polylineCurvature(const std::vector<tracks::LinePoint>& line, int smoothing_passes = 2);

// Closed lines only (a loop); throws std::invalid_argument for an open or too short line.
LineRefineResult refineLineForQss(const std::vector<tracks::LinePoint>& line, const Envelope& envelope,
                                  const LineRefineSettings& settings = {});

}  // namespace game

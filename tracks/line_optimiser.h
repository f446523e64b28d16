#pragma once
// Minimum-curvature line inside a corridor: the racing line of a road (corridor = road width
// minus the car's half width and a margin) and the driven path through cone courses (ISO 3888-2
// lane change, slalom; corridor from the cones' lanes).
//
// Method: the line is P_j = G_j + α_j M_j on a grid G uniform in arc length along the current
// line (at first: a C2 spline through the reference), M_j its left unit normals. The cost is
// Σ κ_j² |u_j| ≈ ∫ κ² ds with the three-point curvature κ_j = (u × w) / |u|³,
// u = (P_{j+1} − P_{j-1}) / 2, w = P_{j+1} − 2 P_j + P_{j-1}, linearised in α (Gauss-Newton):
// a convex QP with a banded (cyclic when closed) Hessian and the corridor as the box
// lo ≤ α ≤ hi. A primal-dual interior-point method solves it exactly (one sparse LDLT per
// iteration). The result becomes the next grid (resampled uniformly, new normals, bounds
// re-derived from the original corridor); a few such outer iterations converge.
// No Bullet, no GL.
#include <vector>

#include "tracks/track.h"

namespace tracks {

struct LineOptimiserSettings {
  // Output sample spacing [m]; made exactly uniform as length / round(length / spacing_m).
  double spacing_m = 1.0;
  // QP grid spacing [m]; 0: the reference's mean sample spacing. The corridor is enforced at
  // the grid samples (tightest bound within ± half a spacing), so keep it ≤ the detail of the
  // corridor (0.5 m for the built-in tracks).
  double qp_spacing_m = 0;
  // Re-linearisations about the last line [-]; stops early once no sample moves 0.1 mm.
  int outer_iterations = 5;
  // Interior-point iterations per linearisation, upper limit [-] (10..25 are needed).
  int qp_iterations = 60;
  // The interior-point method stops when the complementarity gap is below this times the
  // Hessian scale (the cost of a 1 m kink), and the stationarity residual below 1000 times
  // that [-]. Tight because the push that holds a line at an edge can be tiny.
  double qp_tolerance = 1e-12;
  // Weight of Σ Δα² per linearisation relative to the Hessian scale [-]: keeps the problem
  // definite on straights, where any straight line is optimal, without slowing the soft
  // long-wavelength moves that place a line on a long straight.
  double step_damping = 1e-12;
  // Extra (1,2,1)/4 passes over the output curvature [-]; 0: the spline's curvature as is.
  int curvature_smoothing_passes = 0;
};

// What the optimiser did (for tests and diagnostics).
struct LineOptimiserStats {
  int outer_iterations = 0;    // linearisations run
  int qp_iterations = 0;       // interior-point iterations, summed over the linearisations
  int qp_failures = 0;         // QPs that did not converge (their last iterate, feasible, used)
  double last_step_m = 0;      // largest lateral move in the last linearisation [m]
  double max_violation_m = 0;  // largest excursion of an output sample outside the corridor [m]
};

// Minimum-curvature line within a corridor around `reference`.
//
// reference: a polyline; x_m, y_m, z_m are used, s_m and heading_rad are recomputed from the
//   positions. Consecutive duplicate points are skipped.
// closed: a loop. Following the centre-line convention the input may end with a copy of its
//   first point (that copy's bounds are then ignored); the output does end with one, at
//   s = length, with the heading one turn on.
// lo_m[i] ≤ offset ≤ hi_m[i]: how far the line may go left (+) and right (−) of reference point
//   i, perpendicular to the reference [m]; linear in between. One entry per reference point.
//   Open lines have free ends (within their bounds); give lo = hi there to pin them.
//
// Returns samples at uniform arc length along the new line: x, y; z = the reference's height at
// the foot point; s from 0; heading (continuous, not wrapped); signed curvature (+ left) of the
// C2 spline through the optimised samples; width_left_m / width_right_m = distance to the
// corridor's left / right edge (hi − offset, offset − lo at the foot point).
// Throws std::invalid_argument for mismatched sizes, lo > hi (naming the index), non-finite
// values, bad settings or too few points.
std::vector<LinePoint> minimumCurvatureLine(const std::vector<LinePoint>& reference, bool closed,
                                            const std::vector<double>& lo_m,
                                            const std::vector<double>& hi_m,
                                            const LineOptimiserSettings& settings = {},
                                            LineOptimiserStats* stats = nullptr);

// Racing line of a road: the corridor is [−(width_right − keep_in), width_left − keep_in] at
// every centre-line sample (each side clamped to 0 where the road is narrower);
// keep_in_m = car half width + margin [m]. Closed if the track is. width_left_m /
// width_right_m of the result are the distances to the road edges (not to the corridor).
// Named compute… so that it does not read like Track::racingLine(), the stored line.
std::vector<LinePoint> computeRacingLine(const Track& track, double keep_in_m,
                                         const LineOptimiserSettings& settings = {},
                                         LineOptimiserStats* stats = nullptr);

}  // namespace tracks

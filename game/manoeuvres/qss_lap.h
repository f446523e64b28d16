#pragma once
// Quasi-steady-state (QSS) lap-time bound: the fastest speed profile a point mass with the
// car's measured g-g-v envelope can drive along a given line. Pure functions, no Bullet, no
// track: a line is its arc length, curvature and grade, so a test can feed a circle or a
// straight and check the result by hand.
//
// The method (the classic QSS lap simulation):
//  1. lateral limit: at every point v_lat = sqrt(a_y,max(v) / |κ|), iterated because a_y,max
//     depends on v (aero, load transfer), capped at the envelope's top speed;
//  2. forward pass: v² grows by 2·a_x·ds with a_x = a_x,max(v)·sqrt(1 − (a_y/a_y,max)²) − g·grade
//     (the envelope's a_x,max already has drag and rolling resistance in it: it was measured);
//  3. backward pass: the same with the braking limit (+ g·grade: uphill helps the brakes);
//  4. the profile is the minimum of the three; lap time = Σ ds / mean speed of each step.
// A closed line is swept twice from its slowest point so the profile joins up at the start.
#include <string>
#include <vector>

namespace game {

// One row of the g-g-v envelope: the car's limits at one speed on level ground.
struct EnvelopeRow {
  double speed_mps = 0;       // [m/s]
  double lat_max_mps2 = 0;    // steady lateral acceleration limit (the smaller of left/right) [m/s^2], > 0
  double accel_max_mps2 = 0;  // longitudinal acceleration limit, drag included [m/s^2] (may be <= 0 past top speed)
  double brake_max_mps2 = 0;  // braking deceleration limit, drag included [m/s^2], > 0
};

// The limits against speed, linearly interpolated between rows and held beyond the last ones.
struct Envelope {
  std::vector<EnvelopeRow> rows;  // ascending speed, at least one
  double top_speed_mps = 0;       // no profile goes faster [m/s]; 0: the last row's speed

  double latMax(double v_mps) const;
  double accelMax(double v_mps) const;
  double brakeMax(double v_mps) const;
  double topSpeed() const;
};

// One point of a line, at arc length s from the start.
struct QssLinePoint {
  double s_m = 0;            // [m], strictly increasing
  double curvature_1pm = 0;  // signed curvature [1/m] (the sign is irrelevant here)
  double grade = 0;          // dz/ds [-], + uphill
};

struct QssSettings {
  bool closed = true;             // a loop: the last point joins the first after `closing_ds_m`
  double closing_ds_m = 0;        // arc length from the last point back to the first (closed) [m], >= 0
  double start_speed_mps = -1;    // open line: speed at the first point; < 0 = free (lateral limit) [m/s]
  double end_speed_mps = -1;      // open line: speed at the last point; < 0 = free [m/s]
  int lateral_iterations = 60;    // fixed-point iterations for v = sqrt(a_y,max(v)/|κ|) [-], >= 1
  double gravity_mps2 = 9.80665;  // [m/s^2]
};

struct QssResult {
  std::vector<double> speed_mps;      // the profile, one per line point [m/s]
  std::vector<double> lateral_mps;    // lateral limit alone, per point [m/s]
  double lap_s = 0;                   // time along the line (closed: one whole lap) [s]
  double length_m = 0;                // [m]
  double min_speed_mps = 0, max_speed_mps = 0;
};

// The speed that the lateral limit allows on curvature |κ| (fixed-point iteration from the top speed).
double lateralLimitSpeed(const Envelope& e, double abs_curvature_1pm, int iterations = 60);

// Throws std::invalid_argument for fewer than two points, non-increasing s or an empty envelope.
QssResult solveQss(const std::vector<QssLinePoint>& line, const Envelope& envelope,
                   const QssSettings& settings = {});

}  // namespace game

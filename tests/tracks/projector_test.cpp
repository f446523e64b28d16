// Track projector: s, lateral offset (+ left) and index against known geometry.
#include "tracks/projector.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "test_util.h"

namespace tracks {
namespace {

using test::builtIn;

TEST(TrackProjector, StraightGivesXAsSAndYAsOffset) {
  const Track& t = builtIn("brake-test");
  const TrackProjector proj(t);
  for (double x : {0.0, 1.26, 499.9, 1000.0})
    for (double y : {-3.0, 0.0, 2.5}) {
      const Projection p = proj.project(x, y);
      EXPECT_NEAR(p.s_m, x, 1e-9);
      EXPECT_NEAR(p.offset_m, y, 1e-9);  // + left of +x is +y
      EXPECT_NEAR(p.width_left_m, 6, 1e-12);
    }
}

TEST(TrackProjector, CircleGivesArcLengthAndRadialOffset) {
  // Skid pad: centre (0, 0), radius 200 m, CCW from (0, -200): left is inwards.
  const Track& t = builtIn("skidpad");
  const TrackProjector proj(t);
  int hint = -1;
  for (double s = 0; s < 1256; s += 37.7) {
    const double a = s / 200 - std::numbers::pi / 2;
    const double r = 195;  // 5 m inside
    const Projection p = proj.project(r * std::cos(a), r * std::sin(a), hint);
    EXPECT_NEAR(p.s_m, s, 0.01);  // chord vs. arc of 0.5 m samples: < 1 mm
    EXPECT_NEAR(p.offset_m, 5, 0.001);
    EXPECT_NEAR(proj.pointAt(s).x_m, 200 * std::cos(a), 1e-3);
    hint = p.index;
  }
}

TEST(TrackProjector, HintedAndGlobalAgreeAndFarPointsWork) {
  const Track& t = builtIn("race");
  const TrackProjector proj(t);
  int hint = 0;
  for (size_t i = 0; i < t.centreLine().size(); i += 50) {
    const LinePoint& lp = t.centreLine()[i];
    const double x = lp.x_m - 3 * std::sin(lp.heading_rad),
                 y = lp.y_m + 3 * std::cos(lp.heading_rad);
    const Projection g = proj.project(x, y);
    const Projection h = proj.project(x, y, hint);
    EXPECT_NEAR(g.s_m, h.s_m, 1e-9);
    EXPECT_NEAR(g.offset_m, 3, 1e-3);
    hint = h.index;
  }
  // Far outside the track's bounding box, the global search still finds the nearest point.
  const Projection far = proj.project(-5000, -5000);
  double best = 1e300;
  for (const LinePoint& p : t.centreLine())
    best = std::min(best, std::hypot(p.x_m + 5000, p.y_m + 5000));
  EXPECT_NEAR(far.distance_m, best, 0.5);
}

}  // namespace
}  // namespace tracks

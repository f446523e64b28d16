#pragma once
// Small shared set-ups for the physics tests: a flat or sloped ground and one vehicle.
#include <cmath>
#include <memory>

#include "physics/car_settings.h"
#include "physics/vehicle.h"
#include "physics/world.h"
#include "tracks/track.h"

namespace physics_test {

inline tracks::Track slopedGround(double size_m, double slope_deg, double mu) {
  tracks::Track t = tracks::Track::flat(size_m, mu, 1.0);
  const double grade = std::tan(slope_deg * 3.14159265358979323846 / 180);
  for (tracks::HeightTile& tile : t.tiles_) {
    for (int j = 0; j < tile.ny; ++j)
      for (int i = 0; i < tile.nx; ++i)
        tile.height_m[size_t(j) * tile.nx + i] = float(grade * (tile.origin_x_m + i * tile.spacing_m));
    tile.min_height_m = float(grade * tile.origin_x_m);
    tile.max_height_m = float(grade * (tile.origin_x_m + (tile.nx - 1) * tile.spacing_m));
  }
  return t;
}

struct Rig {
  Rig(tracks::Track t, tracks::StartPose start, double speed_mps = 0, int gear = 1,
      physics::CarSettings car = physics::loadCar(physics::defaultCarPath()))
      : track(std::move(t)), world(track), vehicle(world, car, start, speed_mps, gear) {}
  void run(double seconds, const physics::VehicleControls& c) {
    const long long n = std::llround(seconds / world.step_s());
    for (long long k = 0; k < n; ++k) {
      vehicle.setControls(c);
      world.step();
    }
  }
  tracks::Track track;
  physics::World world;
  physics::Vehicle vehicle;
};

}  // namespace physics_test

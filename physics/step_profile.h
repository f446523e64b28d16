#pragma once
// Where a tick's time goes, part by part (`esplab bench`'s breakdown). Nothing is timed unless a
// profile is attached (Vehicle::setProfile, game::Simulation::setProfile): without one a step
// reads no clock. With one, each part costs a steady_clock read (~20-30 ns) at its end.
#include <chrono>

namespace physics {

struct StepProfile {
  // Inside the vehicle update (Bullet calls it from World::step).
  double rays_s = 0;        // suspension rays against the terrain tile under each wheel [s]
  double suspension_s = 0;  // springs, dampers, bump stops, anti-roll bars [s]
  double tyres_s = 0;       // Magic Formula forces, low-speed damping, contact impulses [s]
  double wheels_s = 0;      // aero, wheel spin, drivetrain, brakes, transient slip [s]
  double state_s = 0;       // VehicleState and the chassis-terrain contact filter [s]
  double world_step_s = 0;  // all of World::step (the vehicle update above plus Bullet's own) [s]
  // Around it, in game::Simulation and the run loop.
  double esp_s = 0;          // the ESP controller's update [s]
  double driver_s = 0;       // the driver's command [s]
  double bookkeeping_s = 0;  // lap timing, metrics, telemetry after the step [s]
  long long ticks = 0;

  // Bullet's share of World::step: broadphase, the solver, integration, cones [s].
  double bullet_s() const { return world_step_s - (rays_s + suspension_s + tyres_s + wheels_s + state_s); }
};

// Laps of one step into a profile's fields; a no-op without a profile.
class StepClock {
 public:
  explicit StepClock(StepProfile* profile) : profile_(profile) {
    if (profile_) last_ = std::chrono::steady_clock::now();
  }
  // Adds the time since the last lap (or construction) to `field`.
  void lap(double StepProfile::*field) {
    if (!profile_) return;
    const auto now = std::chrono::steady_clock::now();
    profile_->*field += std::chrono::duration<double>(now - last_).count();
    last_ = now;
  }

 private:
  StepProfile* profile_;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace physics

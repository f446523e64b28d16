#pragma once
// Driving with keys: a key is on or off, a car wants smooth inputs. The steering wheel turns at
// a limited rate toward the lock a held arrow asks for, returns to centre when released, and its
// lock shrinks with speed (what a person does with a real wheel); the pedals ramp up while held
// and down when released. KeyboardSmoother is the pure part (tested alone); KeyboardSource
// turns key events into ControlFrames through it.
#include <array>
#include <cstdint>

#include "game/play/control_source.h"
#include "game/play/keys.h"

namespace game::play {

struct KeyboardSettings {
  double full_lock_wheel_rad = 7.34;  // steering-wheel lock at standstill [rad]: the car's ratio
                                      // × its road-wheel limit (997: 14.5 × 29° = 420°), > 0
  double steer_ratio = 14.5;          // steering-wheel to road-wheel angle [-], > 0
  double wheelbase_m = 2.35;          // [m], > 0
  // Above a speed the lock is what turns the car at this lateral acceleration on a neutral
  // steering model (δ = L a / v²), a little past the grip of dry road so the limit is reachable.
  double lock_lat_accel_mps2 = 12;    // [m/s²], > 0
  double min_lock_fraction = 0.03;    // the lock never shrinks below this share of full lock [-]
  double steer_time_s = 0.30;         // time to turn from centre to the current lock [s], > 0
  double centre_time_s = 0.20;        // time to return from the lock to centre [s], > 0
  double throttle_rise_per_s = 4.0;   // throttle ramp while the key is held [1/s] (0 → 1 in 0.25 s)
  double throttle_fall_per_s = 8.0;   // throttle ramp after release [1/s]
  double brake_rise_per_s = 5.0;      // brake ramp while held [1/s] (0 → 1 in 0.2 s)
  double brake_fall_per_s = 10.0;     // brake ramp after release [1/s]
};

// Which driving keys are down.
struct HeldControls {
  std::array<bool, size_t(Control::Count)> down{};
  bool operator[](Control c) const { return down[size_t(c)]; }
};

// Steering-wheel lock the keys may reach at a speed [rad].
double keyboardSteerLock_rad(const KeyboardSettings& s, double speed_mps);

// The smoothed steering wheel [rad] and pedals [0, 1]: a pure state advanced by dt.
struct SmoothedControls {
  double steer_wheel_rad = 0;
  double throttle = 0;
  double brake = 0;
};
SmoothedControls smoothKeys(const KeyboardSettings& s, const SmoothedControls& now,
                            const HeldControls& held, double speed_mps, double dt_s);

class KeyboardSource : public ControlSource {
 public:
  KeyboardSource(const KeyboardSettings& settings, double step_s);
  // A key went down or up (GLFW key code; repeats are not events). The GLFW callback and the
  // --script-keys player both call this.
  void onKey(int glfw_key, bool down);
  input::ControlFrame sample(long long tick, double speed_mps) override;
  std::string name() const override { return "keyboard"; }
  // Forget held keys and ramps (on a restart the car starts with the pedals released).
  void reset();

 private:
  KeyboardSettings settings_;
  double step_s_;
  HeldControls held_;
  SmoothedControls smooth_;
  uint32_t pending_actions_ = 0;
};

}  // namespace game::play

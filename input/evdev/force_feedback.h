#pragma once
// Force feedback: a pure function from what the tyres and the car do to effect levels, and a
// small device interface to upload them (a live evdev device, or a recording fake in tests).
// The aligning torque is an input number: the tyre model computes it (physics/ is not linked).
#include <vector>

namespace input::evdev {

struct ForceFeedbackInputs {
  double aligning_torque_nm = 0;  // front tyres' torque about the steering axes, + turns the wheels left (ISO 8855 z) [N·m]
  double speed_mps = 0;           // vehicle speed [m/s]
  bool abs_active = false;        // ABS modulating a brake this tick
  bool kerb_contact = false;      // a wheel on a kerb or rumble strip
};

struct ForceFeedbackSettings {
  double gain = 1.0;                   // overall strength, the profile's gain [0, 1]
  double full_scale_torque_nm = 40;    // aligning torque that gives the full constant force [N·m]
  double standstill_speed_mps = 3;     // below this the centring spring fades in (parking feel) [m/s]
  double standstill_spring = 0.6;      // centring spring at 0 m/s, share of the device's strongest [0, 1]
  double kerb_rumble = 0.6;            // strong-motor rumble on a kerb [0, 1]
  double abs_rumble = 0.35;            // weak-motor rumble while ABS works (the pedal's pulsing) [0, 1]
};

struct ForceFeedbackLevels {
  double constant = 0;       // force on the rim, + turns the wheel left, [-1, 1] of the device's full force
  double spring = 0;         // centring spring strength [0, 1]
  double rumble_strong = 0;  // [0, 1]
  double rumble_weak = 0;    // [0, 1]
};

// The wheel feels what the tyres do to the rack: the constant force follows the aligning
// torque with its sign (in a left turn the torque is negative, pulling the wheel back right),
// scaled by full_scale_torque_nm and clipped to ±1. At standstill the tyres give no aligning
// torque, so a spring fades in below standstill_speed_mps to keep the wheel centred. Kerbs and
// ABS shake the wheel. Everything is multiplied by gain.
ForceFeedbackLevels forceFeedback(const ForceFeedbackInputs& in, const ForceFeedbackSettings& s);

// Where effect levels go.
class ForceFeedbackDevice {
 public:
  virtual ~ForceFeedbackDevice() = default;
  // Sends the levels; false if the device refused (it may lack an effect).
  virtual bool upload(const ForceFeedbackLevels& levels) = 0;
  // The device went away (unplugged): its effects died with its file descriptor, and the number
  // may already belong to another file, so nothing may be sent to it any more, not even a stop.
  virtual void deviceLost() {}
};

// Keeps every upload (tests).
class RecordingForceFeedback : public ForceFeedbackDevice {
 public:
  bool upload(const ForceFeedbackLevels& levels) override {
    uploads.push_back(levels);
    return true;
  }
  std::vector<ForceFeedbackLevels> uploads;
};

// A live device's effects through EVIOCSFF (upload or update an effect) and EV_FF writes
// (play it). Only the effects the device lists (FF_CONSTANT, FF_SPRING, FF_RUMBLE) are used.
// The fd belongs to the caller (LiveSource::fd(), opened read-write).
class EvdevForceFeedback : public ForceFeedbackDevice {
 public:
  EvdevForceFeedback(int fd, bool has_constant, bool has_spring, bool has_rumble);
  ~EvdevForceFeedback() override;  // stops the effects it started
  bool upload(const ForceFeedbackLevels& levels) override;
  void deviceLost() override;

 private:
  bool send(int& id, void* effect);
  int fd_;
  bool has_constant_, has_spring_, has_rumble_;
  int constant_id_ = -1, spring_id_ = -1, rumble_id_ = -1;
};

}  // namespace input::evdev

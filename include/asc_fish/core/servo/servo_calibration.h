#pragma once
// ServoCalibration: how each joint's angle maps onto a servo controller channel's pulse width.
//   pulse_us = centre_us + direction * us_per_rad * angle_rad,
// sent to the Maestro in quarter-microseconds. The reverse map turns a reported position back into an
// angle. A pulse outside [min_us, max_us] is never sent: it is clamped there (the servo's mechanical
// range), independently of the joint-angle clamps upstream.
#include <array>
#include <cstdint>
#include <string>

#include "asc_fish/core/sim/fish_types.h"

namespace asc_fish {

struct ServoChannelCalibration {
  int channel = 0;           // Maestro channel, 0..23
  double centre_us = 1500.0; // pulse at joint angle 0
  double us_per_rad = 2000.0 / 3.14159265358979323846;  // pulse change per radian (> 0): 1000 us per 90 deg
  int direction = 1;         // +1 or -1: which way the servo turns for a positive angle
  double min_us = 500.0;     // pulse range the servo accepts
  double max_us = 2500.0;
};

class ServoCalibration {
 public:
  using Channels = std::array<ServoChannelCalibration, kNumJoints>;

  // Throws std::invalid_argument when validate(channels) is not empty.
  explicit ServoCalibration(const Channels& channels);
  // Empty when usable, else what is wrong (names the joint, the field and the value). Checks:
  // channels 0..23 and distinct, 0 < min_us < centre_us < max_us <= 4095, us_per_rad finite > 0,
  // direction +-1.
  static std::string validate(const Channels& channels);

  // Quarter-microsecond target for a joint angle (non-finite angles give the centre).
  std::uint16_t toTarget(int joint, double angle_rad) const;
  // Joint angle for a reported quarter-microsecond position.
  double toAngle(int joint, std::uint16_t position_qus) const;
  // True when a reported position lies in the calibrated pulse range (0 means "no pulses": the
  // servo is off, so its angle is unknown).
  bool plausible(int joint, std::uint16_t position_qus) const;

  const ServoChannelCalibration& channel(int joint) const { return channels_[joint]; }

 private:
  Channels channels_;
};

}  // namespace asc_fish

#include "asc_fish/core/cpg/travelling_wave.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace asc_fish {

JointVector TravellingWave::at(double t) const {
  JointVector q;
  for (int i = 0; i < kNumJoints; ++i) {
    q[i] = offset[i] + amplitude[i] * std::sin(2.0 * M_PI * frequency_hz * t - i * phase_lag);
  }
  return q;
}

void TravellingWave::validate() const {
  auto fail = [](const std::string& what, double v) {
    std::ostringstream msg;
    msg << "travelling wave: " << what << " = " << v << " is out of range";
    throw std::invalid_argument(msg.str());
  };
  if (!std::isfinite(frequency_hz) || frequency_hz <= 0.0 || frequency_hz > 5.0) fail("frequency_hz", frequency_hz);
  if (!std::isfinite(phase_lag) || std::abs(phase_lag) > M_PI) fail("phase_lag", phase_lag);
  for (int i = 0; i < kNumJoints; ++i) {
    if (!std::isfinite(amplitude[i]) || amplitude[i] < 0.0) fail("amplitude[" + std::to_string(i) + "]", amplitude[i]);
    if (!std::isfinite(offset[i]) || std::abs(offset[i]) + amplitude[i] > kJointLimit)
      fail("offset[" + std::to_string(i) + "]", offset[i]);
  }
}

TravellingWave handGait() { return TravellingWave{}; }

}  // namespace asc_fish

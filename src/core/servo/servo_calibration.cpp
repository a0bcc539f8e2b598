#include "asc_fish/core/servo/servo_calibration.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "asc_fish/core/servo/maestro_protocol.h"

namespace asc_fish {

std::string ServoCalibration::validate(const Channels& channels) {
  std::ostringstream err;
  for (int j = 0; j < kNumJoints; ++j) {
    const auto& c = channels[j];
    const std::string& n = jointNames()[j];
    if (c.channel < 0 || c.channel > maestro::kMaxChannel) {
      err << "channel of " << n << " must be 0.." << maestro::kMaxChannel << ", got " << c.channel;
    } else if (!std::isfinite(c.us_per_rad) || c.us_per_rad <= 0.0) {
      err << "us_per_rad of " << n << " must be finite and > 0, got " << c.us_per_rad;
    } else if (c.direction != 1 && c.direction != -1) {
      err << "direction of " << n << " must be 1 or -1, got " << c.direction;
    } else if (!(std::isfinite(c.min_us) && std::isfinite(c.max_us) && c.min_us > 0.0 &&
                 c.max_us <= 4095.0 && c.min_us < c.max_us)) {
      err << "pulse range of " << n << " must satisfy 0 < min_us < max_us <= 4095, got [" << c.min_us
          << ", " << c.max_us << "]";
    } else if (!std::isfinite(c.centre_us) || c.centre_us <= c.min_us || c.centre_us >= c.max_us) {
      err << "centre_us of " << n << " must lie strictly inside [" << c.min_us << ", " << c.max_us
          << "], got " << c.centre_us;
    } else {
      for (int k = 0; k < j; ++k) {
        if (channels[k].channel == c.channel) {
          err << "channel of " << n << " is " << c.channel << ", already used by " << jointNames()[k];
          break;
        }
      }
    }
    if (!err.str().empty()) return err.str();
  }
  return {};
}

ServoCalibration::ServoCalibration(const Channels& channels) : channels_(channels) {
  const std::string err = validate(channels);
  if (!err.empty()) throw std::invalid_argument("ServoCalibration: " + err);
}

std::uint16_t ServoCalibration::toTarget(int joint, double angle_rad) const {
  const auto& c = channels_.at(joint);
  double us = c.centre_us;
  if (std::isfinite(angle_rad)) us += c.direction * c.us_per_rad * angle_rad;
  us = std::clamp(us, c.min_us, c.max_us);
  return static_cast<std::uint16_t>(std::lround(us * 4.0));
}

double ServoCalibration::toAngle(int joint, std::uint16_t position_qus) const {
  const auto& c = channels_.at(joint);
  return (position_qus / 4.0 - c.centre_us) / (c.direction * c.us_per_rad);
}

bool ServoCalibration::plausible(int joint, std::uint16_t position_qus) const {
  const auto& c = channels_.at(joint);
  const double us = position_qus / 4.0;
  return us >= c.min_us - 0.25 && us <= c.max_us + 0.25;
}

}  // namespace asc_fish

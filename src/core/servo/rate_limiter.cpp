#include "asc_fish/core/servo/rate_limiter.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace asc_fish {

std::string JointLimits::validate() const {
  std::ostringstream err;
  for (int j = 0; j < kNumJoints; ++j) {
    const std::string& n = jointNames()[j];
    if (!std::isfinite(lower[j]) || !std::isfinite(upper[j]) || lower[j] > upper[j]) {
      err << "limits of " << n << " must be finite with lower <= upper, got [" << lower[j] << ", "
          << upper[j] << "]";
      return err.str();
    }
    if (lower[j] < -kJointLimit - 1e-12 || upper[j] > kJointLimit + 1e-12) {
      err << "limits of " << n << " must lie within +-" << kJointLimit << " rad (the fish's +-50 deg), got ["
          << lower[j] << ", " << upper[j] << "]";
      return err.str();
    }
    if (!std::isfinite(max_speed[j]) || max_speed[j] <= 0.0) {
      err << "max_speed of " << n << " must be finite and > 0 rad/s, got " << max_speed[j];
      return err.str();
    }
  }
  if (!std::isfinite(max_dt) || max_dt <= 0.0) {
    err << "max_dt must be finite and > 0 s, got " << max_dt;
    return err.str();
  }
  return {};
}

RateLimiter::RateLimiter(const JointLimits& limits) : limits_(limits) {
  const std::string err = limits.validate();
  if (!err.empty()) throw std::invalid_argument("RateLimiter: " + err);
  reset(JointVector::Zero());
}

JointVector RateLimiter::clampToLimits(const JointVector& q) const {
  return q.cwiseMax(limits_.lower).cwiseMin(limits_.upper);
}

JointVector RateLimiter::maxStep(double dt) const {
  const double d = std::isfinite(dt) ? std::clamp(dt, 0.0, limits_.max_dt) : 0.0;
  return limits_.max_speed * d;
}

const JointVector& RateLimiter::step(const JointVector& target, double dt) {
  const JointVector max_step = maxStep(dt);
  for (int j = 0; j < kNumJoints; ++j) {
    if (!std::isfinite(target[j])) continue;  // hold: a bad target never moves a servo
    const double goal = std::clamp(target[j], limits_.lower[j], limits_.upper[j]);
    const double delta = std::clamp(goal - position_[j], -max_step[j], max_step[j]);
    // position_ is always inside the limits and goal is too, so the sum stays inside; the clamp only
    // absorbs rounding.
    position_[j] = std::clamp(position_[j] + delta, limits_.lower[j], limits_.upper[j]);
  }
  return position_;
}

void RateLimiter::reset(const JointVector& position) {
  JointVector p = position;
  for (int j = 0; j < kNumJoints; ++j) {
    if (!std::isfinite(p[j])) p[j] = 0.0;
  }
  position_ = clampToLimits(p);
}

}  // namespace asc_fish

#pragma once
// RateLimiter: the last line of defence before a servo. It keeps the joint position it last sent and
// moves it toward a target no faster than each servo's rated speed, and never outside the joint's
// limits. ServoMux and the servo driver both use it, so the same guarantee holds at both ends.
#include <string>

#include "asc_fish/core/sim/fish_types.h"

namespace asc_fish {

struct JointLimits {
  JointVector lower = JointVector::Constant(-kJointLimit);  // rad
  JointVector upper = JointVector::Constant(kJointLimit);   // rad
  JointVector max_speed = JointVector::Constant(6.0);       // rad/s, the servo's rated speed
  // Longest time step one tick may use: after a gap (no ticks for a while) the output still moves
  // only max_speed * max_dt, so a stalled clock or a late tick cannot produce a jump.
  double max_dt = 0.1;  // s

  // Empty when usable, else what is wrong (names the field and the value).
  std::string validate() const;
};

class RateLimiter {
 public:
  // Throws std::invalid_argument when limits.validate() is not empty.
  explicit RateLimiter(const JointLimits& limits);

  // Moves toward `target` (clamped into the limits; a non-finite entry holds that joint) by at most
  // max_speed * dt per joint, dt clamped into [0, max_dt] (a non-finite dt counts as 0).
  const JointVector& step(const JointVector& target, double dt);

  // Sets the current position (clamped into the limits; non-finite entries become 0 then clamped).
  void reset(const JointVector& position);

  const JointVector& position() const { return position_; }
  const JointLimits& limits() const { return limits_; }
  // max_speed * clamp(dt, 0, max_dt): the largest change step() allows for this dt.
  JointVector maxStep(double dt) const;
  JointVector clampToLimits(const JointVector& q) const;

 private:
  JointLimits limits_;
  JointVector position_ = JointVector::Zero();
};

}  // namespace asc_fish

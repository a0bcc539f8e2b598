#pragma once
// A hand-written reference for the compensator: a proportional law on the heading error, the same
// offset on every joint, clamped to +-limit (K_l). It is what the learnt compensator must at least
// match in perturbed worlds (docs/robustness.md), and evidence of what K_l allows. A positive offset
// on all joints turns the fish clockwise (swim_gait --offset 0.02,0.02,0.02,0.02 --seconds 20: yaw
// -0.54 rad), so the law is u = -gain * theta_e, theta_e = bearing to the target - heading.
#include <Eigen/Core>

#include "asc_fish/core/learning/compensator_observation.h"
#include "asc_fish/core/sim/fish_types.h"

namespace asc_fish {

// Throws std::invalid_argument when gain or limit is negative or not finite.
JointVector headingFeedback(const FishState& s, const Eigen::Vector2d& target, double gain, double limit);

// The same law on the course error (bearing minus the filtered direction of travel, the "course"
// observation's entries 18-19) instead of the heading error: the head's yaw swings with the tail beat
// and a current carries the fish off its heading, but the course is where it goes. Stateful (the
// course filter): one per stream of episodes.
class CourseFeedback {
 public:
  // Throws std::invalid_argument when gain or limit is negative or not finite.
  CourseFeedback(double gain, double limit);
  JointVector operator()(const FishState& s, const Eigen::Vector2d& target, const JointVector& cpg_command);

 private:
  double gain_, limit_;
  CompensatorObserver observe_{"course"};
};

}  // namespace asc_fish

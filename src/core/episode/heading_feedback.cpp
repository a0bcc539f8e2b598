#include "asc_fish/core/episode/heading_feedback.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "asc_fish/core/learning/compensator_observation.h"

namespace asc_fish {

JointVector headingFeedback(const FishState& s, const Eigen::Vector2d& target, double gain, double limit) {
  if (!std::isfinite(gain) || gain < 0.0) throw std::invalid_argument("heading feedback gain must be >= 0, got " + std::to_string(gain));
  if (!std::isfinite(limit) || limit < 0.0) throw std::invalid_argument("heading feedback limit must be >= 0, got " + std::to_string(limit));
  const double u = std::clamp(-gain * headingError(s.pose, target), -limit, limit);
  return JointVector::Constant(u);
}

CourseFeedback::CourseFeedback(double gain, double limit) : gain_(gain), limit_(limit) {
  headingFeedback(FishState{}, Eigen::Vector2d(1.0, 0.0), gain, limit);  // the same checks, the same messages
}

JointVector CourseFeedback::operator()(const FishState& s, const Eigen::Vector2d& target, const JointVector& cpg_command) {
  const Eigen::VectorXd o = observe_(s, target, cpg_command);
  const double error = std::atan2(o[kCompensatorObsDim + 1], o[kCompensatorObsDim]);
  return JointVector::Constant(std::clamp(-gain_ * error, -limit_, limit_));
}

}  // namespace asc_fish

#include "asc_fish/core/learning/compensator_observation.h"

#include "asc_fish/core/episode/reward.h"
#include "asc_fish/core/util/to_text.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace asc_fish {

namespace {
constexpr double kPi = 3.14159265358979323846;

double wrapAngle(double a) {
  a = std::remainder(a, 2.0 * kPi);  // in [-pi, pi]
  return a <= -kPi ? a + 2.0 * kPi : a;
}
}  // namespace

double headingError(const Pose2D& pose, const Eigen::Vector2d& target) {
  const double dx = target.x() - pose.x;
  const double dy = target.y() - pose.y;
  if (dx == 0.0 && dy == 0.0) return 0.0;
  return wrapAngle(std::atan2(dy, dx) - pose.yaw);
}

std::string firstNonFiniteInput(const FishState& s, const Eigen::Vector2d& target,
                                const JointVector& cpg_command) {
  const auto bad = [](double v) { return !std::isfinite(v); };
  if (bad(s.pose.x)) return "state.pose.x";
  if (bad(s.pose.y)) return "state.pose.y";
  if (bad(s.pose.yaw)) return "state.pose.yaw";
  if (bad(s.v_forward)) return "state.v_forward";
  if (bad(s.v_lateral)) return "state.v_lateral";
  if (bad(s.yaw_rate)) return "state.yaw_rate";
  for (int j = 0; j < kNumJoints; ++j) {
    if (bad(s.q[j])) return "state.q[" + std::to_string(j) + "]";
    if (bad(s.dq[j])) return "state.dq[" + std::to_string(j) + "]";
    if (bad(cpg_command[j])) return "cpg_command[" + std::to_string(j) + "]";
  }
  if (bad(target.x())) return "target.x";
  if (bad(target.y())) return "target.y";
  return "";
}

Eigen::VectorXd compensatorObservation(const FishState& s, const Eigen::Vector2d& target,
                                       const JointVector& cpg_command) {
  const std::string bad = firstNonFiniteInput(s, target, cpg_command);
  if (!bad.empty()) {
    throw std::invalid_argument("compensatorObservation: " + bad + " is not finite");
  }
  Eigen::VectorXd o(kCompensatorObsDim);
  const double distance = std::hypot(target.x() - s.pose.x, target.y() - s.pose.y);
  const double theta_e = headingError(s.pose, target);
  o[0] = distance / kObsDistanceScale;
  o[1] = std::cos(theta_e);
  o[2] = std::sin(theta_e);
  o[3] = s.v_forward / kObsSpeedScale;
  o[4] = s.v_lateral / kObsSpeedScale;
  o[5] = s.yaw_rate / kObsYawRateScale;
  o.segment<kNumJoints>(6) = s.q / kJointLimit;
  o.segment<kNumJoints>(10) = s.dq / kObsJointVelocityScale;
  o.segment<kNumJoints>(14) = cpg_command / kJointLimit;
  return o;
}

int observationDim(const std::string& observation) {
  if (observation == "heading") return kCompensatorObsDim;
  if (observation == "course") return kCourseObsDim;
  if (observation == "steer") return kSteerObsDim;
  if (observation == "track") return kTrackObsDim;
  throw std::invalid_argument("observation '" + observation + "' is not heading, course, steer or track");
}

std::string observationForDim(int obs_dim) {
  if (obs_dim == kCompensatorObsDim) return "heading";
  if (obs_dim == kCourseObsDim) return "course";
  if (obs_dim == kSteerObsDim) return "steer";
  if (obs_dim == kTrackObsDim) return "track";
  throw std::invalid_argument("an observation of " + std::to_string(obs_dim) + " entries is not heading (" +
                              std::to_string(kCompensatorObsDim) + "), course (" + std::to_string(kCourseObsDim) +
                              "), steer (" + std::to_string(kSteerObsDim) + ") or track (" +
                              std::to_string(kTrackObsDim) + ")");
}

Eigen::VectorXd observationFromCourse(const Eigen::VectorXd& course_observation, int obs_dim) {
  if (course_observation.size() != kCourseObsDim) {
    throw std::invalid_argument("observationFromCourse: a course observation has " + std::to_string(kCourseObsDim) +
                                " entries, got " + std::to_string(course_observation.size()));
  }
  if (obs_dim == kCourseObsDim) return course_observation;
  if (obs_dim == kCompensatorObsDim) return course_observation.head(kCompensatorObsDim);
  if (obs_dim == kSteerObsDim) {
    Eigen::VectorXd o(kSteerObsDim);
    o.head<6>() = course_observation.head<6>();
    o.tail<2>() = course_observation.tail<2>();
    return o;
  }
  if (obs_dim == kTrackObsDim) {
    Eigen::VectorXd o(kTrackObsDim);
    o[0] = course_observation[0];
    o.tail<2>() = course_observation.tail<2>();
    return o;
  }
  observationForDim(obs_dim);  // throws, naming the sizes
  return {};
}

std::vector<double> mirrorSigns(const std::string& observation) {
  Eigen::VectorXd course = -Eigen::VectorXd::Ones(kCourseObsDim);
  for (int i : {0, 1, 3, 18}) course(i) = 1.0;  // distance, cos of the heading error, forward speed, cos of the course error
  const Eigen::VectorXd s = observationFromCourse(course, observationDim(observation));
  return std::vector<double>(s.data(), s.data() + s.size());
}

std::vector<double> coursePrior(const std::string& observation, double gain, double action_scale) {
  const int dim = observationDim(observation);
  if (dim == kCompensatorObsDim) {
    throw std::invalid_argument("a course prior needs the course error, which observation '" + observation +
                                "' does not hold (course, steer or track do)");
  }
  if (!std::isfinite(gain) || gain < 0.0) throw std::invalid_argument("course prior gain must be >= 0, got " + toText(gain));
  if (!std::isfinite(action_scale) || action_scale <= 0.0) {
    throw std::invalid_argument("course prior: the action scale must be > 0, got " + toText(action_scale));
  }
  Eigen::VectorXd course = Eigen::VectorXd::Zero(kCourseObsDim);
  course(kCompensatorObsDim + 1) = -gain / action_scale;  // the sine of the course error
  const Eigen::VectorXd p = observationFromCourse(course, dim);
  return std::vector<double>(p.data(), p.data() + p.size());
}

CompensatorObserver::CompensatorObserver(const std::string& observation)
    : dim_(observationDim(observation)), course_(dim_ != kCompensatorObsDim) {}

double CompensatorObserver::course() const {
  // Below 1 mm/s the direction of the filtered velocity is noise: the heading stands in.
  return std::hypot(vx_, vy_) > 1e-3 ? std::atan2(vy_, vx_) : yaw_;
}

Eigen::VectorXd CompensatorObserver::operator()(const FishState& s, const Eigen::Vector2d& target,
                                                const JointVector& cpg_command) {
  const Eigen::VectorXd base = compensatorObservation(s, target, cpg_command);
  if (!course_) return base;
  if (!std::isfinite(s.vx_world) || !std::isfinite(s.vy_world) || !std::isfinite(s.time)) {
    throw std::invalid_argument("compensatorObservation: state.vx_world/vy_world/time is not finite");
  }
  if (!started_ || s.time < last_time_) {
    started_ = true;
    vx_ = s.vx_world;
    vy_ = s.vy_world;
    yaw_ = s.pose.yaw;
    last_time_ = s.time;
  } else if (s.time > last_time_) {
    const double dt = s.time - last_time_;
    const double a = dt / (kCourseFilterTau + dt);
    vx_ += a * (s.vx_world - vx_);
    vy_ += a * (s.vy_world - vy_);
    yaw_ = s.pose.yaw;
    last_time_ = s.time;
  }
  Eigen::VectorXd o(kCourseObsDim);
  o.head<kCompensatorObsDim>() = base;
  const double dx = target.x() - s.pose.x, dy = target.y() - s.pose.y;
  const double error = (dx == 0.0 && dy == 0.0) ? 0.0 : wrapAngle(std::atan2(dy, dx) - course());
  o[kCompensatorObsDim] = std::cos(error);
  o[kCompensatorObsDim + 1] = std::sin(error);
  return dim_ == kCourseObsDim ? o : observationFromCourse(o, dim_);
}

double courseShapedReward(double reward, const Eigen::VectorXd& course_observation, double weight) {
  if (!std::isfinite(weight) || weight < 0.0) {
    throw std::invalid_argument("courseShapedReward: weight " + std::to_string(weight) + " must be >= 0");
  }
  if (weight == 0.0) return reward;
  const Eigen::Index n = course_observation.size();
  if (n != kCourseObsDim && n != kSteerObsDim && n != kTrackObsDim) {
    throw std::invalid_argument("courseShapedReward: a course, steer or track observation has " +
                                std::to_string(kCourseObsDim) + ", " + std::to_string(kSteerObsDim) + " or " +
                                std::to_string(kTrackObsDim) + " entries, got " + std::to_string(n));
  }
  const double error = std::atan2(course_observation[n - 1], course_observation[n - 2]);
  return reward - weight * std::abs(error);
}

double compensatorReward(const FishState& s, const Eigen::Vector2d& target, double v_cap,
                         double beta) {
  return compensatorReward(s, target, v_cap, beta, servoPower(s));
}

double compensatorReward(const FishState& s, const Eigen::Vector2d& target, double v_cap, double beta,
                         double power) {
  if (!std::isfinite(v_cap) || v_cap < 0.0) {
    throw std::invalid_argument("compensatorReward: v_cap " + std::to_string(v_cap) + " must be >= 0");
  }
  if (!std::isfinite(beta) || beta < 0.0) {
    throw std::invalid_argument("compensatorReward: beta " + std::to_string(beta) + " must be >= 0");
  }
  const std::string bad = firstNonFiniteInput(s, target, JointVector::Zero());
  if (!bad.empty() || !std::isfinite(s.vx_world) || !std::isfinite(s.vy_world) ||
      !s.tau.allFinite() || !std::isfinite(power)) {
    throw std::invalid_argument("compensatorReward: non-finite input " +
                                (bad.empty() ? std::string("state.vx_world/vy_world/tau or power") : bad));
  }
  // The same eq. 7 as the in-process trainer's Task (core Reward).
  return Reward(RewardParams{v_cap, beta})(s, target, power).reward;
}

}  // namespace asc_fish

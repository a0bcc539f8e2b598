#pragma once
// Pendulum: the classic swing-up task (gym's Pendulum-v1 dynamics and cost), used to prove that
// the compensator learners learn. State (theta, theta_dot), theta = 0 upright; observation
// (cos theta, sin theta, theta_dot); torque within +-2; reward -(theta^2 + 0.1 theta_dot^2 +
// 0.001 u^2) with theta wrapped to [-pi, pi); an episode is 200 steps of 0.05 s. A random policy
// scores about -1200 per episode, a good one about -150.
#include <Eigen/Core>

#include "asc_fish/core/learning/compensator.h"
#include "asc_fish/core/util/random.h"

namespace asc_fish {

class Pendulum {
 public:
  static constexpr double kMaxTorque = 2.0;
  static constexpr double kMaxSpeed = 8.0;
  static constexpr double kDt = 0.05;
  static constexpr int kEpisodeSteps = 200;
  static constexpr int kObsDim = 3;

  // theta uniform in [-pi, pi), theta_dot uniform in [-1, 1].
  void reset(Rng& rng);
  void reset(double theta, double theta_dot);
  // Applies torque u (clamped to +-kMaxTorque) for one step; returns the reward.
  double step(double u);
  Eigen::VectorXd observation() const;
  double theta() const { return theta_; }
  double thetaDot() const { return theta_dot_; }

 private:
  double theta_ = 0.0;
  double theta_dot_ = 0.0;
};

// Trains c on the pendulum for `steps` environment steps (episodes of kEpisodeSteps, the time limit
// bootstrapped, not terminal), one update() per step. c must take kObsDim observations and one
// action; its actionScale() is the torque bound. Returns the mean return of the training episodes
// completed in the last fifth of the budget.
double trainOnPendulum(Compensator& c, long steps, std::uint64_t seed);
// Mean return of `episodes` episodes with the deterministic (deployed) action.
double evaluateOnPendulum(Compensator& c, int episodes, std::uint64_t seed);

}  // namespace asc_fish

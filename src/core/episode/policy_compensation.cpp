#include "asc_fish/core/episode/policy_compensation.h"

#include "asc_fish/core/learning/compensator_observation.h"

namespace asc_fish {

CompensatorFn actingOnMean(Compensator* policy) {
  if (!policy) return nullptr;
  return [policy, observe = CompensatorObserver(policy->config().observation)](
             const FishState& s, const Eigen::Vector2d& target, const JointVector& u_g) mutable {
    const Eigen::VectorXd a = policy->act(observe(s, target, u_g), true);
    JointVector j;
    for (int i = 0; i < kNumJoints; ++i) j[i] = a[i];
    return j;
  };
}

}  // namespace asc_fish

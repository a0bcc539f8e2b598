#pragma once
// Reward: the per-tick objective of both modules (paper eq. 7-8),
//   r = cos(theta_e) * min(v_m, v_o) - beta * P,    P = sum_j |tau_j * dq_j|
// theta_e: the angle between the fish's heading and the direction from its nose to the current target.
// v_m: the nose's velocity along the heading (FishState::v_forward). With cos(theta_e) in front this
//      makes cos(theta_e) * v_m the speed towards the target for a fish swimming nose first.
// v_o: the speed cap (eq. 8): speed above it earns nothing, so once the fish is fast enough only
//      saving power raises the reward.
// beta: the price of servo power (m/s per W).
#include <Eigen/Core>

#include "asc_fish/core/sim/fish_types.h"

namespace asc_fish {

struct RewardParams {
  double v_cap = 0.22;  // v_o, m/s, > 0
  double beta = 0.05;   // >= 0
  // Throws std::invalid_argument naming the field and value.
  void validate() const;
};

struct RewardTerms {
  double reward = 0.0;
  double cos_heading_error = 1.0;  // cos(theta_e)
  double speed = 0.0;              // v_m
  double capped_speed = 0.0;       // min(v_m, v_o)
  double power = 0.0;              // P (W)
};

// sum_j |tau_j * dq_j| at one instant.
double servoPower(const FishState& state);

class Reward {
 public:
  explicit Reward(const RewardParams& params);
  // power: P over the tick (W). At the target itself (distance 0) cos(theta_e) is taken as 1.
  RewardTerms operator()(const FishState& state, const Eigen::Vector2d& target, double power) const;
  const RewardParams& params() const { return params_; }

 private:
  RewardParams params_;
};

}  // namespace asc_fish

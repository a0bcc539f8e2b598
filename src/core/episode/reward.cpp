#include "asc_fish/core/episode/reward.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace asc_fish {

void RewardParams::validate() const {
  if (!std::isfinite(v_cap) || v_cap <= 0.0) {
    throw std::invalid_argument("reward.v_cap = " + std::to_string(v_cap) + " must be finite and > 0");
  }
  if (!std::isfinite(beta) || beta < 0.0) {
    throw std::invalid_argument("reward.beta = " + std::to_string(beta) + " must be finite and >= 0");
  }
}

double servoPower(const FishState& state) { return state.tau.cwiseProduct(state.dq).cwiseAbs().sum(); }

Reward::Reward(const RewardParams& params) : params_(params) { params_.validate(); }

RewardTerms Reward::operator()(const FishState& state, const Eigen::Vector2d& target,
                               double power) const {
  RewardTerms t;
  const Eigen::Vector2d to(target.x() - state.pose.x, target.y() - state.pose.y);
  const double dist = to.norm();
  if (dist > 1e-12) {
    // cos of the angle between the unit heading and the unit direction to the target.
    t.cos_heading_error = (std::cos(state.pose.yaw) * to.x() + std::sin(state.pose.yaw) * to.y()) / dist;
  }
  t.speed = state.v_forward;
  t.capped_speed = std::min(t.speed, params_.v_cap);
  t.power = power;
  t.reward = t.cos_heading_error * t.capped_speed - params_.beta * power;
  return t;
}

}  // namespace asc_fish

#pragma once
// Deep Deterministic Policy Gradient (Lillicrap et al. 2016), the alternative the paper compares:
// a deterministic actor a = K_l * tanh(f(s)), one critic, Polyak-averaged target actor and critic,
// and Gaussian exploration noise (std config.exploration_noise * K_l, clipped to +-K_l).
// Like Sac, the critic sees the normalised action a / K_l.
#include <string>

#include "asc_fish/core/learning/actor_critic.h"

namespace asc_fish {

template <typename S>
class DdpgT : public ActorCriticT<S> {
 public:
  using Base = ActorCriticT<S>;
  using typename Base::Batch, typename Base::Matrix, typename Base::RowVector, typename Base::Vector;

  // Throws std::invalid_argument for a bad config (or one whose algorithm is not "ddpg").
  explicit DdpgT(const CompensatorConfig& config);

  UpdateStats update() override;

  // Critic loss mean((Q(s, a) - y)^2), y = r + gamma (1 - done) Q'(s', tanh(actor'(s'))).
  double criticLoss(const Batch& batch, Vector* grad_q);
  // Actor loss -mean(Q(s, tanh(actor(s)))).
  double actorLoss(const Matrix& obs, Vector* grad_actor);

  Mlp<S>& actorNet() { return actor_; }
  Mlp<S>& qNet() { return q_; }
  Mlp<S>& actorTarget() { return actor_target_; }
  Mlp<S>& qTarget() { return q_target_; }

 private:
  // tanh(actor(s)), plus clipped Gaussian noise when exploring.
  Eigen::VectorXd policyAction(bool deterministic) override;

  // The shared state, by name (a dependent base's members are not found otherwise).
  using Base::act_dim_, Base::buffer_, Base::config_, Base::obs_dim_, Base::obs_one_, Base::rng_, Base::updates_;

  Mlp<S> actor_, q_, actor_target_, q_target_;
  Adam<S> actor_opt_, q_opt_;

  Batch batch_;
  Matrix sa_, y_, d_q_, d_in_, d_actor_;
  Vector grad_q_, grad_actor_;
  RowVector target_;
  typename Mlp<S>::Cache c_actor_, c_actor_t_, c_q_, c_q_t_, c_act_;
};

extern template class DdpgT<float>;
extern template class DdpgT<double>;
using Ddpg = DdpgT<float>;
using DdpgD = DdpgT<double>;

}  // namespace asc_fish

#include "asc_fish/core/learning/ddpg.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace asc_fish {

template <typename S>
DdpgT<S>::DdpgT(const CompensatorConfig& config)
    : Base(config, "ddpg", "Ddpg"),
      actor_(this->network(config.obs_dim, config.act_dim)),
      q_(this->network(config.obs_dim + config.act_dim, 1)) {
  this->initialiseWithTarget(actor_, actor_target_);
  this->initialiseWithTarget(q_, q_target_);
  actor_opt_ = this->optimiser(actor_.numParams());
  q_opt_ = this->optimiser(q_.numParams());
  this->setFileContents({&actor_, &q_, &actor_target_, &q_target_}, {}, {&actor_opt_, &q_opt_});
}

template <typename S>
Eigen::VectorXd DdpgT<S>::policyAction(bool deterministic) {
  Eigen::VectorXd y = actor_.forward(obs_one_, c_act_).col(0).template cast<double>().array().tanh().matrix();
  if (!deterministic) {
    Eigen::VectorXd noise(act_dim_);
    for (int i = 0; i < act_dim_; ++i) noise[i] = rng_.normal();
    this->correlateNoise(noise);
    for (int i = 0; i < act_dim_; ++i) y[i] = std::clamp(y[i] + config_.exploration_noise * noise[i], -1.0, 1.0);
  }
  return y;
}

template <typename S>
double DdpgT<S>::criticLoss(const Batch& batch, Vector* grad_q) {
  const Eigen::Index n = batch.obs.cols();
  sa_.resize(obs_dim_ + act_dim_, n);
  sa_.topRows(obs_dim_) = batch.next_obs;
  sa_.bottomRows(act_dim_) = actor_target_.forward(batch.next_obs, c_actor_t_).array().tanh();
  const Matrix& qt = q_target_.forward(sa_, c_q_t_);
  target_ = batch.reward.array() + S(config_.gamma) * (S(1) - batch.done.array()) * qt.array();
  sa_.topRows(obs_dim_) = batch.obs;
  sa_.bottomRows(act_dim_) = batch.action;
  const Matrix& q = q_.forward(sa_, c_q_);
  const S inv_n = S(1) / static_cast<S>(n);
  const double loss = static_cast<double>((q - target_).squaredNorm() * inv_n);
  if (grad_q != nullptr) this->criticGradient(q_, c_q_, q, target_, inv_n, d_q_, grad_q);
  return loss;
}

template <typename S>
double DdpgT<S>::actorLoss(const Matrix& obs, Vector* grad_actor) {
  const Eigen::Index n = obs.cols();
  const S inv_n = S(1) / static_cast<S>(n);
  y_ = actor_.forward(obs, c_actor_).array().tanh();
  sa_.resize(obs_dim_ + act_dim_, n);
  sa_.topRows(obs_dim_) = obs;
  sa_.bottomRows(act_dim_) = y_;
  const Matrix& q = q_.forward(sa_, c_q_);
  const double loss = -static_cast<double>(q.sum() * inv_n);
  if (grad_actor == nullptr) return loss;
  d_q_ = Matrix::Constant(1, n, -inv_n);
  q_.backward(c_q_, d_q_, nullptr, &d_in_);
  d_actor_ = d_in_.bottomRows(act_dim_).array() * (S(1) - y_.array().square());
  grad_actor->setZero(actor_.numParams());
  actor_.backward(c_actor_, d_actor_, grad_actor, nullptr);
  return loss;
}

template <typename S>
UpdateStats DdpgT<S>::update() {
  UpdateStats stats;
  const Eigen::Index need = std::max<Eigen::Index>(config_.update_after, config_.batch_size);
  if (buffer_.size() < need || buffer_.size() == 0) return stats;
  buffer_.sample(config_.batch_size, rng_, batch_);
  stats.critic_loss = criticLoss(batch_, &grad_q_);
  q_opt_.step(q_.params(), grad_q_);
  stats.actor_loss = actorLoss(batch_.obs, &grad_actor_);
  actor_opt_.step(actor_.params(), grad_actor_);
  const S tau = static_cast<S>(config_.tau);
  q_target_.params() = (S(1) - tau) * q_target_.params() + tau * q_.params();
  actor_target_.params() = (S(1) - tau) * actor_target_.params() + tau * actor_.params();
  ++updates_;
  stats.updated = true;
  return stats;
}

template class DdpgT<float>;
template class DdpgT<double>;

}  // namespace asc_fish

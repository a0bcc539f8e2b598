#pragma once
// Soft Actor-Critic (Haarnoja et al. 2018, with the automatic temperature of the second paper):
// a squashed Gaussian actor a = K_l * tanh(mu + sigma * eps) per joint, twin Q critics with
// Polyak-averaged targets, the clipped double-Q target, and a learned temperature alpha.
//
// The temperature trap. With K_l = 0.02 the log-density of the applied action a = K_l * y is
// log p(y) - act_dim * log K_l, i.e. about +15.6 nats higher for four joints. Measured there, the
// entropy can never reach the usual target -act_dim (the policy would need an applied spread wider
// than +-K_l, which tanh forbids), so the temperature loss pushes alpha up without bound and the
// entropy bonus swamps the reward. We avoid it by taking the log-probability in the unscaled tanh
// space: log p(y), the constant -act_dim * log K_l Jacobian of the fixed scale dropped. The
// target entropy -act_dim then means what it means for a unit action box, whatever K_l is (it is
// the same as a scaled-space target of -act_dim + act_dim * log K_l). The critics also see the
// normalised action y, so the whole learner is independent of K_l except for the output scale.
//
// Scalar type: float for speed (Sac); double (SacD) for the finite-difference gradient tests.
#include <string>
#include <vector>

#include "asc_fish/core/learning/actor_critic.h"

namespace asc_fish {

template <typename S>
class SacT : public ActorCriticT<S> {
 public:
  // log sigma is clamped to this range (CleanRL/SB3 use the same), outside it its gradient is 0.
  static constexpr double kLogStdMin = -5.0;
  static constexpr double kLogStdMax = 2.0;

  using Base = ActorCriticT<S>;
  using typename Base::Batch, typename Base::Matrix, typename Base::RowVector, typename Base::Vector;

  // Throws std::invalid_argument for a bad config (or one whose algorithm is not "sac").
  explicit SacT(const CompensatorConfig& config);

  UpdateStats update() override;

  double alpha() const;
  double targetEntropy() const { return target_entropy_; }

  // ---- the losses, exposed so tests can check their gradients against finite differences.
  // Critic loss mean((Q1 - y)^2) + mean((Q2 - y)^2) with y = r + gamma (1 - done)
  // (min(Q1', Q2')(s', a') - alpha log pi(a'|s')), a' drawn with the noise eps_next
  // (act_dim x n). Writes d loss / d params of Q1 and Q2 when the pointers are not null.
  double criticLoss(const Batch& batch, const Matrix& eps_next, Vector* grad_q1, Vector* grad_q2);
  // Actor loss mean(alpha log pi(a|s) - min(Q1, Q2)(s, a)), a = tanh(mu + sigma eps), plus
  // prior_weight * mean ||mu - prior . s||^2 with a prior (CompensatorConfig::prior_weight),
  // reparameterised with the noise eps. Writes the actor's parameter gradient and the batch's
  // tanh-space log-probabilities (for the temperature) when the pointers are not null.
  double actorLoss(const Matrix& obs, const Matrix& eps, Vector* grad_actor, RowVector* log_prob);
  // Temperature loss -mean(log_alpha * (log_prob + target_entropy)); d / d log_alpha to *grad.
  double alphaLoss(const RowVector& log_prob, double* grad) const;

  // The networks (their params() are mutable for tests), and the temperature.
  Mlp<S>& actorNet() { return actor_; }
  Mlp<S>& q1Net() { return q1_; }
  Mlp<S>& q2Net() { return q2_; }
  Mlp<S>& q1Target() { return q1_target_; }
  Mlp<S>& q2Target() { return q2_target_; }
  double logAlpha() const { return log_alpha_[0]; }
  void setLogAlpha(double v) { log_alpha_[0] = static_cast<S>(v); }

  // The tanh-space sample and its log-probability for given noise: y = tanh(mu + sigma eps),
  // log pi(y|s), computed stably as log N(eps) - log sigma - 2 (log 2 - u - softplus(-2u)).
  void samplePolicy(const Matrix& obs, const Matrix& eps, Matrix* y, RowVector* log_prob);

 private:
  struct PolicyWork {
    typename Mlp<S>::Cache cache;
    // With a mirror or prior: [o, M o] (mirror), and the output as the policy uses it: the mean
    // (its odd part with a mirror, plus prior . o) over log sigma (its even part with a mirror).
    Matrix both, shaped;
    RowVector prior_term;
    Matrix log_std, std, u, y;
    RowVector log_prob;
  };
  // The actor's mean and unclamped log sigma rows for obs (config.mirror: odd under it, config.prior:
  // the mean shifted by prior . o; see there).
  const Matrix& actorOutput(const Matrix& obs, PolicyWork& w);
  // Forward of the actor on obs with noise eps into w (y, log_prob, and what backward needs).
  void policyForward(const Matrix& obs, const Matrix& eps, PolicyWork& w);
  // d min(Q1, Q2) / d action for the samples cols of the forward in full, for which net is the
  // smaller critic (d_q: the loss's gradient w.r.t. that Q), into those columns of d_action_.
  void minCriticActionGradient(const Mlp<S>& net, const typename Mlp<S>::Cache& full,
                               const std::vector<Eigen::Index>& cols, S d_q);
  // tanh(mu) when deterministic, else tanh(mu + sigma eps).
  Eigen::VectorXd policyAction(bool deterministic) override;

  // The shared state, by name (a dependent base's members are not found otherwise).
  using Base::act_dim_, Base::buffer_, Base::config_, Base::obs_dim_, Base::obs_one_, Base::rng_, Base::updates_;

  double target_entropy_ = 0.0;
  Mlp<S> actor_, q1_, q2_, q1_target_, q2_target_;
  Adam<S> actor_opt_, q1_opt_, q2_opt_, alpha_opt_;
  Vector log_alpha_;

  // Workspaces, reused every update so the hot loop does not allocate.
  Batch batch_;
  Matrix eps_, eps_next_, sa_, d_q_, d_in1_, d_action_, d_actor_, d_both_, residual_;
  Vector mirror_;  // CompensatorConfig::mirror; empty: off
  Vector prior_;   // CompensatorConfig::prior; empty: off
  std::vector<Eigen::Index> cols1_, cols2_;
  typename Mlp<S>::Cache c_sub_;
  Vector grad_q1_, grad_q2_, grad_actor_, grad_alpha_;
  RowVector target_, log_prob_;
  PolicyWork work_next_, work_pi_, work_act_;
  typename Mlp<S>::Cache c_q1_, c_q2_, c_q1t_, c_q2t_;
  Matrix eps_one_;
};

extern template class SacT<float>;
extern template class SacT<double>;
using Sac = SacT<float>;
using SacD = SacT<double>;

}  // namespace asc_fish

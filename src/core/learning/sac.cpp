#include "asc_fish/core/learning/sac.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace asc_fish {

namespace {

constexpr double kHalfLog2Pi = 0.91893853320467274178;
constexpr double kLog2 = 0.69314718055994530942;

}  // namespace

template <typename S>
SacT<S>::SacT(const CompensatorConfig& config)
    : Base(config, "sac", "Sac"),
      target_entropy_(config.target_entropy == 0.0 ? -static_cast<double>(config.act_dim)
                                                   : config.target_entropy),
      actor_(this->network(config.obs_dim, 2 * config.act_dim)),
      q1_(this->network(config.obs_dim + config.act_dim, 1)),
      q2_(this->network(config.obs_dim + config.act_dim, 1)) {
  mirror_ = Eigen::Map<const Eigen::VectorXd>(config.mirror.data(), static_cast<Eigen::Index>(config.mirror.size()))
                .template cast<S>();
  prior_ = Eigen::Map<const Eigen::VectorXd>(config.prior.data(), static_cast<Eigen::Index>(config.prior.size()))
               .template cast<S>();
  actor_.initialise(rng_);
  if (config.initial_log_std) {
    // The last layer's log-sigma rows: no weights, the bias the given value (before the critics
    // are drawn, so the random stream and everything else stay as without it).
    const int last = actor_.numLayers() - 1;
    actor_.weights(last, actor_.params()).bottomRows(act_dim_).setZero();
    actor_.biases(last, actor_.params()).tail(act_dim_).setConstant(static_cast<S>(*config.initial_log_std));
  }
  this->initialiseWithTarget(q1_, q1_target_);
  this->initialiseWithTarget(q2_, q2_target_);
  actor_opt_ = this->optimiser(actor_.numParams());
  q1_opt_ = this->optimiser(q1_.numParams());
  q2_opt_ = this->optimiser(q2_.numParams());
  alpha_opt_ = this->optimiser(1);
  log_alpha_ = Vector::Constant(1, static_cast<S>(std::log(config.initial_alpha)));
  grad_alpha_ = Vector::Zero(1);
  this->setFileContents({&actor_, &q1_, &q2_, &q1_target_, &q2_target_}, {&log_alpha_[0]},
                        {&actor_opt_, &q1_opt_, &q2_opt_, &alpha_opt_});
}

template <typename S>
double SacT<S>::alpha() const {
  return std::exp(static_cast<double>(log_alpha_[0]));
}

template <typename S>
const typename SacT<S>::Matrix& SacT<S>::actorOutput(const Matrix& obs, PolicyWork& w) {
  if (mirror_.size() == 0 && prior_.size() == 0) return actor_.forward(obs, w.cache);
  const Eigen::Index n = obs.cols();
  const int a = act_dim_;
  if (mirror_.size() == 0) {
    w.shaped = actor_.forward(obs, w.cache);
  } else {
    // The network sees o and its mirror M o side by side; the mean is the odd part of its mean
    // output, the log sigma the even part of its log sigma output.
    w.both.resize(obs.rows(), 2 * n);
    w.both.leftCols(n) = obs;
    w.both.rightCols(n) = mirror_.asDiagonal() * obs;
    const Matrix& out = actor_.forward(w.both, w.cache);
    w.shaped.resize(2 * a, n);
    w.shaped.topRows(a) = S(0.5) * (out.topLeftCorner(a, n) - out.topRightCorner(a, n));
    w.shaped.bottomRows(a) = S(0.5) * (out.bottomLeftCorner(a, n) + out.bottomRightCorner(a, n));
  }
  if (prior_.size() != 0) {
    w.prior_term.noalias() = prior_.transpose() * obs;
    w.shaped.topRows(a).rowwise() += w.prior_term;
  }
  return w.shaped;
}

template <typename S>
void SacT<S>::policyForward(const Matrix& obs, const Matrix& eps, PolicyWork& w) {
  const Matrix& out = actorOutput(obs, w);
  const int a = act_dim_;
  w.log_std = out.bottomRows(a).cwiseMax(S(kLogStdMin)).cwiseMin(S(kLogStdMax));
  w.std = w.log_std.array().exp();
  w.u = out.topRows(a).array() + w.std.array() * eps.array();
  w.y = w.u.array().tanh();
  // log(1 - tanh(u)^2) = 2 (log 2 - u - softplus(-2u)): no cancellation when |u| is large, where
  // 1 - tanh^2 rounds to zero. softplus(x) = max(x, 0) + log(1 + exp(-|x|)); log rather than
  // log1p, which Eigen does not vectorise: the absolute error is below one ulp of 1.
  const auto m2u = (S(-2) * w.u.array());
  const auto softplus = m2u.max(S(0)) + (S(1) + (-m2u.abs()).exp()).log();
  const auto log_det = S(2) * (S(kLog2) - w.u.array() - softplus);
  w.log_prob = (S(-0.5) * eps.array().square() - w.log_std.array() - S(kHalfLog2Pi) - log_det)
                   .matrix()
                   .colwise()
                   .sum();
}

template <typename S>
void SacT<S>::samplePolicy(const Matrix& obs, const Matrix& eps, Matrix* y, RowVector* log_prob) {
  policyForward(obs, eps, work_act_);
  if (y != nullptr) *y = work_act_.y;
  if (log_prob != nullptr) *log_prob = work_act_.log_prob;
}

template <typename S>
Eigen::VectorXd SacT<S>::policyAction(bool deterministic) {
  eps_one_.resize(act_dim_, 1);
  // The deployed action is the mean's squash, tanh(mu): the sample with eps = 0.
  if (deterministic) {
    eps_one_.setZero();
  } else {
    rng_.fillNormal(eps_one_);
    this->correlateNoise(eps_one_);
  }
  policyForward(obs_one_, eps_one_, work_act_);
  return work_act_.y.col(0).template cast<double>();
}

template <typename S>
double SacT<S>::criticLoss(const Batch& batch, const Matrix& eps_next, Vector* grad_q1,
                           Vector* grad_q2) {
  const Eigen::Index n = batch.obs.cols();
  const S alpha_now = static_cast<S>(alpha());
  policyForward(batch.next_obs, eps_next, work_next_);
  sa_.resize(obs_dim_ + act_dim_, n);
  sa_.topRows(obs_dim_) = batch.next_obs;
  sa_.bottomRows(act_dim_) = work_next_.y;
  const Matrix& q1t = q1_target_.forward(sa_, c_q1t_);
  const Matrix& q2t = q2_target_.forward(sa_, c_q2t_);
  target_ = batch.reward.array() +
            S(config_.gamma) * (S(1) - batch.done.array()) *
                (q1t.array().min(q2t.array()) - alpha_now * work_next_.log_prob.array());
  sa_.topRows(obs_dim_) = batch.obs;
  sa_.bottomRows(act_dim_) = batch.action;
  const Matrix& q1 = q1_.forward(sa_, c_q1_);
  const Matrix& q2 = q2_.forward(sa_, c_q2_);
  const S inv_n = S(1) / static_cast<S>(n);
  const double loss = static_cast<double>(((q1 - target_).squaredNorm() +
                                           (q2 - target_).squaredNorm()) * inv_n);
  if (grad_q1 != nullptr) this->criticGradient(q1_, c_q1_, q1, target_, inv_n, d_q_, grad_q1);
  if (grad_q2 != nullptr) this->criticGradient(q2_, c_q2_, q2, target_, inv_n, d_q_, grad_q2);
  return loss;
}

template <typename S>
double SacT<S>::actorLoss(const Matrix& obs, const Matrix& eps, Vector* grad_actor,
                          RowVector* log_prob) {
  const Eigen::Index n = obs.cols();
  const int a = act_dim_;
  const S alpha_now = static_cast<S>(alpha());
  const S inv_n = S(1) / static_cast<S>(n);
  PolicyWork& w = work_pi_;
  policyForward(obs, eps, w);
  sa_.resize(obs_dim_ + a, n);
  sa_.topRows(obs_dim_) = obs;
  sa_.bottomRows(a) = w.y;
  const Matrix& q1 = q1_.forward(sa_, c_q1_);
  const Matrix& q2 = q2_.forward(sa_, c_q2_);
  double loss = static_cast<double>(
      (alpha_now * w.log_prob.array() - q1.array().min(q2.array())).sum() * inv_n);
  const S prior_weight = static_cast<S>(config_.prior_weight);
  if (prior_weight != S(0)) {
    residual_ = w.shaped.topRows(a);
    residual_.rowwise() -= w.prior_term;
    loss += static_cast<double>(prior_weight * residual_.squaredNorm() * inv_n);
  }
  if (log_prob != nullptr) *log_prob = w.log_prob;
  if (grad_actor == nullptr) return loss;

  // min(Q1, Q2) passes its gradient to the smaller critic of each sample, so each critic's
  // backward runs on its own samples alone: half the work of two whole-batch backwards, whose
  // other columns would carry exact zeros (the result is the same to the bit).
  cols1_.clear();
  cols2_.clear();
  for (Eigen::Index j = 0; j < n; ++j) (q1(0, j) <= q2(0, j) ? cols1_ : cols2_).push_back(j);
  d_action_.resize(a, n);
  minCriticActionGradient(q1_, c_q1_, cols1_, -inv_n);
  minCriticActionGradient(q2_, c_q2_, cols2_, -inv_n);

  // u = mu + sigma eps, y = tanh(u). d log pi / du = 2 tanh(u) (from -log(1 - tanh^2 u)) and
  // d log pi / d log sigma = -1 directly, with eps held fixed (the reparameterisation).
  d_actor_.resize(2 * a, n);
  auto du = d_actor_.topRows(a);
  du = (S(2) * alpha_now * inv_n) * w.y.array() +
       d_action_.array() * (S(1) - w.y.array().square());
  const auto raw_log_std = (mirror_.size() == 0 && prior_.size() == 0 ? w.cache.output() : w.shaped).bottomRows(a).array();
  const auto inside = (raw_log_std >= S(kLogStdMin)) && (raw_log_std <= S(kLogStdMax));
  d_actor_.bottomRows(a) =
      inside.select(du.array() * w.std.array() * eps.array() - alpha_now * inv_n, S(0));
  // The pull towards the prior acts on the mean alone, not through the sample: after log sigma's rows.
  if (prior_weight != S(0)) du += (S(2) * prior_weight * inv_n) * residual_;
  grad_actor->setZero(actor_.numParams());
  if (mirror_.size() == 0) {
    actor_.backward(w.cache, d_actor_, grad_actor, nullptr);
    return loss;
  }
  // Through the odd and even parts (actorOutput) back to the two halves of the network's batch.
  d_both_.resize(2 * a, 2 * n);
  d_both_.topLeftCorner(a, n) = S(0.5) * d_actor_.topRows(a);
  d_both_.topRightCorner(a, n) = S(-0.5) * d_actor_.topRows(a);
  d_both_.bottomLeftCorner(a, n) = S(0.5) * d_actor_.bottomRows(a);
  d_both_.bottomRightCorner(a, n) = S(0.5) * d_actor_.bottomRows(a);
  actor_.backward(w.cache, d_both_, grad_actor, nullptr);
  return loss;
}

template <typename S>
void SacT<S>::minCriticActionGradient(const Mlp<S>& net, const typename Mlp<S>::Cache& full,
                                      const std::vector<Eigen::Index>& cols, S d_q) {
  if (cols.empty()) return;
  const Eigen::Index k = static_cast<Eigen::Index>(cols.size());
  // The input (l = 0) is read only for a parameter gradient, not asked for here: sized, not copied.
  c_sub_.a.resize(full.a.size());
  for (std::size_t l = 0; l < full.a.size(); ++l) {
    c_sub_.a[l].resize(full.a[l].rows(), k);
    if (l == 0) continue;
    for (Eigen::Index j = 0; j < k; ++j) c_sub_.a[l].col(j) = full.a[l].col(cols[j]);
  }
  d_q_.setConstant(1, k, d_q);
  net.backward(c_sub_, d_q_, nullptr, &d_in1_, obs_dim_);  // the action's rows only
  for (Eigen::Index j = 0; j < k; ++j) d_action_.col(cols[j]) = d_in1_.col(j);
}

template <typename S>
double SacT<S>::alphaLoss(const RowVector& log_prob, double* grad) const {
  const double m = static_cast<double>(log_prob.array().mean()) + target_entropy_;
  if (grad != nullptr) *grad = -m;
  return -static_cast<double>(log_alpha_[0]) * m;
}

template <typename S>
UpdateStats SacT<S>::update() {
  UpdateStats stats;
  const Eigen::Index need = std::max<Eigen::Index>(config_.update_after, config_.batch_size);
  if (buffer_.size() < need || buffer_.size() == 0) return stats;
  const Eigen::Index n = config_.batch_size;
  buffer_.sample(n, rng_, batch_);

  eps_next_.resize(act_dim_, n);
  rng_.fillNormal(eps_next_);
  stats.critic_loss = criticLoss(batch_, eps_next_, &grad_q1_, &grad_q2_);
  q1_opt_.step(q1_.params(), grad_q1_);
  q2_opt_.step(q2_.params(), grad_q2_);

  // The actor sees the critics just updated, as in the reference implementations.
  eps_.resize(act_dim_, n);
  rng_.fillNormal(eps_);
  stats.actor_loss = actorLoss(batch_.obs, eps_, &grad_actor_, &log_prob_);
  actor_opt_.step(actor_.params(), grad_actor_);

  if (config_.auto_alpha) {
    double g = 0.0;
    alphaLoss(log_prob_, &g);
    grad_alpha_[0] = static_cast<S>(g);
    alpha_opt_.step(log_alpha_, grad_alpha_);
  }

  const S tau = static_cast<S>(config_.tau);
  q1_target_.params() = (S(1) - tau) * q1_target_.params() + tau * q1_.params();
  q2_target_.params() = (S(1) - tau) * q2_target_.params() + tau * q2_.params();

  ++updates_;
  stats.updated = true;
  stats.alpha = alpha();
  stats.entropy = -static_cast<double>(log_prob_.mean());
  return stats;
}

template class SacT<float>;
template class SacT<double>;

}  // namespace asc_fish

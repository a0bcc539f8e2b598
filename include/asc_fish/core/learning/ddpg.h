#pragma once
// Deep Deterministic Policy Gradient (Lillicrap et al. 2016), the alternative the paper compares:
// a deterministic actor a = K_l * tanh(f(s)), one critic, Polyak-averaged target actor and critic,
// and Gaussian exploration noise (std config.exploration_noise * K_l, clipped to +-K_l).
// Like Sac, the critic sees the normalised action a / K_l.
#include <Eigen/Core>
#include <string>

#include "asc_fish/core/learning/adam.h"
#include "asc_fish/core/learning/compensator.h"
#include "asc_fish/core/learning/learner_file.h"
#include "asc_fish/core/learning/mlp.h"
#include "asc_fish/core/util/random.h"
#include "asc_fish/core/learning/replay_buffer.h"

namespace asc_fish {

template <typename S>
class DdpgT : public Compensator {
 public:
  using Matrix = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
  using Vector = Eigen::Matrix<S, Eigen::Dynamic, 1>;
  using RowVector = Eigen::Matrix<S, 1, Eigen::Dynamic>;
  using Batch = typename ReplayBuffer<S>::Batch;

  // Throws std::invalid_argument for a bad config (or one whose algorithm is not "ddpg").
  explicit DdpgT(const CompensatorConfig& config);

  std::string algorithm() const override { return "ddpg"; }
  const CompensatorConfig& config() const override { return config_; }
  Eigen::VectorXd act(const Eigen::VectorXd& obs, bool deterministic) override;
  void observe(const Eigen::VectorXd& obs, const Eigen::VectorXd& action, double reward,
               const Eigen::VectorXd& next_obs, bool done) override;
  UpdateStats update() override;
  long bufferSize() const override { return static_cast<long>(buffer_.size()); }
  long updates() const override { return updates_; }
  void save(const std::string& path) const override;
  void load(const std::string& path) override;
  void saveLearner(const std::string& path) const override;
  void loadLearner(const std::string& path) override;

  // Critic loss mean((Q(s, a) - y)^2), y = r + gamma (1 - done) Q'(s', tanh(actor'(s'))).
  double criticLoss(const Batch& batch, Vector* grad_q);
  // Actor loss -mean(Q(s, tanh(actor(s)))).
  double actorLoss(const Matrix& obs, Vector* grad_actor);

  Mlp<S>& actorNet() { return actor_; }
  Mlp<S>& qNet() { return q_; }
  Mlp<S>& actorTarget() { return actor_target_; }
  Mlp<S>& qTarget() { return q_target_; }

 private:
  std::vector<double> packValues() const;
  void unpackValues(const std::vector<double>& values);

  CompensatorConfig config_;
  int obs_dim_ = 0, act_dim_ = 0;
  Mlp<S> actor_, q_, actor_target_, q_target_;
  Adam<S> actor_opt_, q_opt_;
  ReplayBuffer<S> buffer_;
  Rng rng_;
  long steps_seen_ = 0;
  long updates_ = 0;

  Batch batch_;
  Matrix sa_, y_, d_q_, d_in_, d_actor_, obs_one_;
  Vector grad_q_, grad_actor_;
  RowVector target_;
  typename Mlp<S>::Cache c_actor_, c_actor_t_, c_q_, c_q_t_, c_act_;
};

extern template class DdpgT<float>;
extern template class DdpgT<double>;
using Ddpg = DdpgT<float>;
using DdpgD = DdpgT<double>;

}  // namespace asc_fish

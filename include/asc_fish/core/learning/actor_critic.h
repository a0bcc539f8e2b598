#pragma once
// What Sac and Ddpg share: a config checked for the algorithm, a replay buffer of normalised
// actions, one random stream, act() (uniform random actions for the first random_steps steps,
// then the policy; the output scaled by K_l) and the policy and learner files (the networks'
// parameters in a fixed order, then the optimisers, buffer, random stream and counters). A learner
// supplies its policy's tanh-space action and, in its constructor, the networks, extra values and
// optimisers its files hold (setFileContents).
#include <Eigen/Core>
#include <cmath>
#include <string>
#include <vector>

#include "asc_fish/core/learning/adam.h"
#include "asc_fish/core/learning/compensator.h"
#include "asc_fish/core/learning/mlp.h"
#include "asc_fish/core/learning/replay_buffer.h"
#include "asc_fish/core/util/random.h"

namespace asc_fish {

template <typename S>
class ActorCriticT : public Compensator {
 public:
  using Matrix = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
  using Vector = Eigen::Matrix<S, Eigen::Dynamic, 1>;
  using RowVector = Eigen::Matrix<S, 1, Eigen::Dynamic>;
  using Batch = typename ReplayBuffer<S>::Batch;

  // The file contents point into the learner itself.
  ActorCriticT(const ActorCriticT&) = delete;
  ActorCriticT& operator=(const ActorCriticT&) = delete;

  std::string algorithm() const override { return algorithm_; }
  const CompensatorConfig& config() const override { return config_; }
  Eigen::VectorXd act(const Eigen::VectorXd& obs, bool deterministic) override;
  void observe(const Eigen::VectorXd& obs, const Eigen::VectorXd& action, double reward,
               const Eigen::VectorXd& next_obs, bool done) override;
  long bufferSize() const override { return static_cast<long>(buffer_.size()); }
  std::vector<StoredTransition> storedTransitions() const override;
  long updates() const override { return updates_; }
  void save(const std::string& path) const override;
  void load(const std::string& path) override;
  void saveLearner(const std::string& path) const override;
  void loadLearner(const std::string& path) override;

 protected:
  // Throws std::invalid_argument for a bad config or one whose algorithm is not `algorithm`
  // (class_name, e.g. "Sac", prefixes the errors of act and observe).
  ActorCriticT(const CompensatorConfig& config, const std::string& algorithm, const std::string& class_name);

  // The policy's action in tanh space ([-1, 1] per joint) for obs_one_, the observation act() was
  // given; deterministic: the deployed action, else an exploring one.
  virtual Eigen::VectorXd policyAction(bool deterministic) = 0;
  // A network of the config's hidden sizes and activation.
  Mlp<S> network(int inputs, int outputs) const;
  // net drawn from the random stream, target a copy of it.
  void initialiseWithTarget(Mlp<S>& net, Mlp<S>& target);
  // Adam for n parameters at the config's learning rate.
  Adam<S> optimiser(Eigen::Index n) const;
  // What the files hold, in their order: the networks' parameters, then the extra values (Sac's
  // log alpha); the learner file also the optimisers' moments.
  void setFileContents(std::vector<Mlp<S>*> networks, std::vector<S*> extra_values, std::vector<Adam<S>*> optimisers);

  // d mean((q - target)^2) / d critic parameters into *grad, q being the critic's output of the
  // forward pass that filled cache (d_q: the workspace for d loss / d q, inv_n: 1 / batch size).
  static void criticGradient(Mlp<S>& critic, typename Mlp<S>::Cache& cache, const Matrix& q, const RowVector& target,
                             S inv_n, Matrix& d_q, Vector* grad);

  // Makes xi, fresh standard normal draws (one per action entry, drawn from rng_ by the caller),
  // the exploring noise: xi itself when exploration_correlation is 0, else rho * the last noise +
  // sqrt(1 - rho^2) * xi (the first: xi), so that every entry stays a standard normal.
  template <typename Derived>
  void correlateNoise(Eigen::MatrixBase<Derived>& xi) {
    const double rho = config_.exploration_correlation;
    if (rho == 0.0) return;
    const double fresh = std::sqrt(1.0 - rho * rho);
    const bool first = noise_.empty();
    noise_.resize(static_cast<std::size_t>(xi.size()));
    for (Eigen::Index i = 0; i < xi.size(); ++i) {
      double& n = noise_[static_cast<std::size_t>(i)];
      n = first ? static_cast<double>(xi(i)) : rho * n + fresh * static_cast<double>(xi(i));
      xi(i) = static_cast<typename Derived::Scalar>(n);
    }
  }

  CompensatorConfig config_;
  int obs_dim_ = 0, act_dim_ = 0;
  ReplayBuffer<S> buffer_;
  Rng rng_;
  long steps_seen_ = 0;
  long updates_ = 0;
  Matrix obs_one_;
  std::vector<double> noise_;  // the exploring noise's last value (correlateNoise; the learner file keeps it)

 private:
  std::vector<double> packValues() const;
  void unpackValues(const std::vector<double>& values);

  std::string algorithm_, class_name_;
  std::vector<Mlp<S>*> networks_;
  std::vector<S*> extra_values_;
  std::vector<Adam<S>*> optimisers_;
};

extern template class ActorCriticT<float>;
extern template class ActorCriticT<double>;

}  // namespace asc_fish

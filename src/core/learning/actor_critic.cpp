#include "asc_fish/core/learning/actor_critic.h"

#include <stdexcept>

#include "asc_fish/core/learning/learner_file.h"

namespace asc_fish {

template <typename S>
ActorCriticT<S>::ActorCriticT(const CompensatorConfig& config, const std::string& algorithm,
                              const std::string& class_name)
    : config_(checkedCompensatorConfig(config, algorithm, class_name.c_str())),
      obs_dim_(config.obs_dim),
      act_dim_(config.act_dim),
      buffer_(config.obs_dim, config.act_dim, config.buffer_capacity),
      rng_(config.seed),
      algorithm_(algorithm),
      class_name_(class_name) {}

template <typename S>
Mlp<S> ActorCriticT<S>::network(int inputs, int outputs) const {
  return Mlp<S>(inputs, config_.hidden_sizes, outputs, activationFromName(config_.activation));
}

template <typename S>
void ActorCriticT<S>::initialiseWithTarget(Mlp<S>& net, Mlp<S>& target) {
  net.initialise(rng_);
  target = net;
}

template <typename S>
Adam<S> ActorCriticT<S>::optimiser(Eigen::Index n) const {
  AdamOptions adam;
  adam.lr = config_.lr;
  return Adam<S>(n, adam);
}

template <typename S>
void ActorCriticT<S>::setFileContents(std::vector<Mlp<S>*> networks, std::vector<S*> extra_values,
                                      std::vector<Adam<S>*> optimisers) {
  networks_ = std::move(networks);
  extra_values_ = std::move(extra_values);
  optimisers_ = std::move(optimisers);
}

template <typename S>
Eigen::VectorXd ActorCriticT<S>::act(const Eigen::VectorXd& obs, bool deterministic) {
  if (obs.size() != obs_dim_ || !obs.allFinite()) {
    throw std::invalid_argument(class_name_ + "::act: observation of size " + std::to_string(obs.size()) +
                                (obs.allFinite() ? "" : " with non-finite entries") + "; expected " +
                                std::to_string(obs_dim_) + " finite values");
  }
  Eigen::VectorXd y(act_dim_);
  if (!deterministic && steps_seen_ < config_.random_steps) {
    for (int i = 0; i < act_dim_; ++i) y[i] = rng_.uniform(-1.0, 1.0);
  } else {
    obs_one_ = obs.cast<S>();
    y = policyAction(deterministic);
  }
  if (!y.allFinite()) throw std::runtime_error(class_name_ + "::act: the policy produced a non-finite action");
  return config_.action_scale * y;
}

template <typename S>
void ActorCriticT<S>::observe(const Eigen::VectorXd& obs, const Eigen::VectorXd& action, double reward,
                              const Eigen::VectorXd& next_obs, bool done) {
  buffer_.add(obs, normalisedAction(action, config_.action_scale, (class_name_ + "::observe").c_str()), reward,
              next_obs, done);
  ++steps_seen_;
}

template <typename S>
void ActorCriticT<S>::criticGradient(Mlp<S>& critic, typename Mlp<S>::Cache& cache, const Matrix& q,
                                     const RowVector& target, S inv_n, Matrix& d_q, Vector* grad) {
  grad->setZero(critic.numParams());
  d_q = S(2) * inv_n * (q - target);
  critic.backward(cache, d_q, grad, nullptr);
}

template <typename S>
std::vector<double> ActorCriticT<S>::packValues() const {
  std::vector<double> v;
  for (const Mlp<S>* net : networks_) {
    for (Eigen::Index i = 0; i < net->numParams(); ++i) v.push_back(net->params()[i]);
  }
  for (const S* x : extra_values_) v.push_back(*x);
  return v;
}

template <typename S>
void ActorCriticT<S>::unpackValues(const std::vector<double>& values) {
  std::size_t k = 0;
  for (Mlp<S>* net : networks_) {
    for (Eigen::Index i = 0; i < net->numParams(); ++i) net->params()[i] = static_cast<S>(values[k++]);
  }
  for (S* x : extra_values_) *x = static_cast<S>(values[k++]);
}

template <typename S>
void ActorCriticT<S>::save(const std::string& path) const {
  savePolicyValues(path, algorithm_, config_, packValues());
}

template <typename S>
void ActorCriticT<S>::load(const std::string& path) {
  unpackValues(loadPolicyValues(path, config_, packValues().size()));
  // The optimiser moments belong to the parameters they were accumulated for.
  for (Adam<S>* opt : optimisers_) opt->reset();
}

template <typename S>
std::vector<StoredTransition> ActorCriticT<S>::storedTransitions() const {
  std::vector<StoredTransition> out(static_cast<std::size_t>(buffer_.size()));
  for (Eigen::Index i = 0; i < buffer_.size(); ++i) {
    StoredTransition& t = out[static_cast<std::size_t>(i)];
    buffer_.get(i, &t.obs, &t.action, &t.reward, &t.next_obs, &t.done);
    t.action *= config_.action_scale;  // the buffer holds a / K_l
  }
  return out;
}

template <typename S>
void ActorCriticT<S>::saveLearner(const std::string& path) const {
  const std::vector<const Adam<S>*> optimisers(optimisers_.begin(), optimisers_.end());
  saveLearnerFile<S>(path, algorithm_, config_, packValues(), optimisers, buffer_, rng_, steps_seen_, updates_,
                     noise_);
}

template <typename S>
void ActorCriticT<S>::loadLearner(const std::string& path) {
  const LearnerRefs<S> refs{optimisers_, &buffer_, &rng_, &steps_seen_, &updates_, &noise_};
  unpackValues(loadLearnerFile(path, config_, packValues().size(), refs));
}

template class ActorCriticT<float>;
template class ActorCriticT<double>;

}  // namespace asc_fish

#include "asc_fish/core/replay_buffer.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace asc_fish {

template <typename S>
ReplayBuffer<S>::ReplayBuffer(int obs_dim, int act_dim, Eigen::Index capacity) {
  if (obs_dim < 1 || act_dim < 1 || capacity < 1) {
    throw std::invalid_argument("ReplayBuffer: obs_dim " + std::to_string(obs_dim) + ", act_dim " +
                                std::to_string(act_dim) + ", capacity " +
                                std::to_string(capacity) + "; all must be >= 1");
  }
  obs_.resize(obs_dim, capacity);
  action_.resize(act_dim, capacity);
  next_obs_.resize(obs_dim, capacity);
  reward_.resize(capacity);
  done_.resize(capacity);
}

template <typename S>
void ReplayBuffer<S>::add(const Eigen::Ref<const Eigen::VectorXd>& obs,
                          const Eigen::Ref<const Eigen::VectorXd>& action, double reward,
                          const Eigen::Ref<const Eigen::VectorXd>& next_obs, bool done) {
  if (obs.size() != obs_.rows() || next_obs.size() != obs_.rows() ||
      action.size() != action_.rows()) {
    throw std::invalid_argument("ReplayBuffer::add: sizes obs " + std::to_string(obs.size()) +
                                ", action " + std::to_string(action.size()) + ", next_obs " +
                                std::to_string(next_obs.size()) + "; expected " +
                                std::to_string(obs_.rows()) + ", " +
                                std::to_string(action_.rows()) + ", " +
                                std::to_string(obs_.rows()));
  }
  if (!obs.allFinite() || !action.allFinite() || !next_obs.allFinite() || !std::isfinite(reward)) {
    throw std::invalid_argument("ReplayBuffer::add: non-finite transition refused");
  }
  obs_.col(next_) = obs.cast<S>();
  action_.col(next_) = action.cast<S>();
  next_obs_.col(next_) = next_obs.cast<S>();
  reward_[next_] = static_cast<S>(reward);
  done_[next_] = done ? S(1) : S(0);
  next_ = (next_ + 1) % capacity();
  if (size_ < capacity()) ++size_;
}

template <typename S>
void ReplayBuffer<S>::sample(Eigen::Index n, Rng& rng, Batch& batch) const {
  if (size_ == 0) throw std::logic_error("ReplayBuffer::sample: the buffer is empty");
  batch.obs.resize(obs_.rows(), n);
  batch.action.resize(action_.rows(), n);
  batch.next_obs.resize(obs_.rows(), n);
  batch.reward.resize(n);
  batch.done.resize(n);
  // Draw every index first and prefetch the columns: a large buffer does not fit in cache and
  // the gather would otherwise wait on each miss in turn.
  indices_.resize(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    indices_[j] = static_cast<Eigen::Index>(rng.uniformInt(static_cast<std::uint64_t>(size_)));
    __builtin_prefetch(obs_.col(indices_[j]).data());
    __builtin_prefetch(next_obs_.col(indices_[j]).data());
    __builtin_prefetch(action_.col(indices_[j]).data());
  }
  for (Eigen::Index j = 0; j < n; ++j) {
    const Eigen::Index i = indices_[j];
    batch.obs.col(j) = obs_.col(i);
    batch.action.col(j) = action_.col(i);
    batch.next_obs.col(j) = next_obs_.col(i);
    batch.reward[j] = reward_[i];
    batch.done[j] = done_[i];
  }
}

template class ReplayBuffer<float>;
template class ReplayBuffer<double>;

}  // namespace asc_fish

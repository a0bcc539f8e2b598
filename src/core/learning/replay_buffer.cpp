#include "asc_fish/core/learning/replay_buffer.h"

#include <algorithm>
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

template <typename S>
void ReplayBuffer<S>::save(BinaryWriter& w) const {
  w.put(static_cast<std::int64_t>(obs_.rows()));
  w.put(static_cast<std::int64_t>(action_.rows()));
  w.put(static_cast<std::int64_t>(capacity()));
  w.put(static_cast<std::int64_t>(size_));
  w.put(static_cast<std::int64_t>(next_));
  // The filled columns only: the ring fills from column 0, so they are the first size_.
  const auto n = static_cast<std::uint64_t>(size_);
  w.putArray(obs_.data(), n * obs_.rows());
  w.putArray(action_.data(), n * action_.rows());
  w.putArray(next_obs_.data(), n * next_obs_.rows());
  w.putArray(reward_.data(), n);
  w.putArray(done_.data(), n);
}

template <typename S>
void ReplayBuffer<S>::load(BinaryReader& r) {
  const auto obs_dim = r.get<std::int64_t>("the replay buffer's shape");
  const auto act_dim = r.get<std::int64_t>("the replay buffer's shape");
  const auto capacity = r.get<std::int64_t>("the replay buffer's shape");
  const auto size = r.get<std::int64_t>("the replay buffer's size");
  const auto next = r.get<std::int64_t>("the replay buffer's position");
  if (obs_dim != obs_.rows() || act_dim != action_.rows() || capacity != this->capacity()) {
    r.fail("holds a replay buffer of obs " + std::to_string(obs_dim) + ", action " + std::to_string(act_dim) +
           ", capacity " + std::to_string(capacity) + "; this one is " + std::to_string(obs_.rows()) + ", " +
           std::to_string(action_.rows()) + ", " + std::to_string(this->capacity()));
  }
  if (size < 0 || size > capacity || next < 0 || next >= capacity || (size < capacity && next != size)) {
    r.fail("is corrupted (replay buffer size " + std::to_string(size) + ", position " + std::to_string(next) + ")");
  }
  const std::vector<S> obs = r.getArray<S>("the replay buffer's observations", size * obs_dim);
  const std::vector<S> action = r.getArray<S>("the replay buffer's actions", size * act_dim);
  const std::vector<S> next_obs = r.getArray<S>("the replay buffer's next observations", size * obs_dim);
  const std::vector<S> reward = r.getArray<S>("the replay buffer's rewards", size);
  const std::vector<S> done = r.getArray<S>("the replay buffer's done flags", size);
  std::copy(obs.begin(), obs.end(), obs_.data());
  std::copy(action.begin(), action.end(), action_.data());
  std::copy(next_obs.begin(), next_obs.end(), next_obs_.data());
  std::copy(reward.begin(), reward.end(), reward_.data());
  std::copy(done.begin(), done.end(), done_.data());
  size_ = size;
  next_ = next;
}

template class ReplayBuffer<float>;
template class ReplayBuffer<double>;

}  // namespace asc_fish

#include "asc_fish/core/learning/replay_buffer.h"

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#ifdef __linux__
#include <sys/mman.h>
#endif

namespace asc_fish {

template <typename S>
ReplayBuffer<S>::ReplayBuffer(int obs_dim, int act_dim, Eigen::Index capacity)
    : obs_dim_(obs_dim), act_dim_(act_dim) {
  if (obs_dim < 1 || act_dim < 1 || capacity < 1) {
    throw std::invalid_argument("ReplayBuffer: obs_dim " + std::to_string(obs_dim) + ", act_dim " +
                                std::to_string(act_dim) + ", capacity " +
                                std::to_string(capacity) + "; all must be >= 1");
  }
  act_row_ = obs_dim;
  next_row_ = act_row_ + act_dim;
  reward_row_ = next_row_ + obs_dim;
  done_row_ = reward_row_ + 1;
  data_.resize(done_row_ + 1, capacity);
#ifdef MADV_HUGEPAGE
  // Ask for 2 MB pages (the kernel's transparent huge pages in "madvise" mode, as here): uniform
  // samples of a buffer of tens of megabytes otherwise miss the TLB on almost every transition.
  // Only a hint: refused or unsupported, nothing changes but the speed.
  constexpr std::uintptr_t kHuge = std::uintptr_t{1} << 21;
  const auto begin = reinterpret_cast<std::uintptr_t>(data_.data());
  const std::uintptr_t first = (begin + kHuge - 1) & ~(kHuge - 1);
  const std::uintptr_t last = (begin + static_cast<std::uintptr_t>(data_.size()) * sizeof(S)) & ~(kHuge - 1);
  if (last > first) madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
#endif
}

template <typename S>
void ReplayBuffer<S>::add(const Eigen::Ref<const Eigen::VectorXd>& obs,
                          const Eigen::Ref<const Eigen::VectorXd>& action, double reward,
                          const Eigen::Ref<const Eigen::VectorXd>& next_obs, bool done) {
  if (obs.size() != obs_dim_ || next_obs.size() != obs_dim_ || action.size() != act_dim_) {
    throw std::invalid_argument("ReplayBuffer::add: sizes obs " + std::to_string(obs.size()) +
                                ", action " + std::to_string(action.size()) + ", next_obs " +
                                std::to_string(next_obs.size()) + "; expected " +
                                std::to_string(obs_dim_) + ", " + std::to_string(act_dim_) + ", " +
                                std::to_string(obs_dim_));
  }
  if (!obs.allFinite() || !action.allFinite() || !next_obs.allFinite() || !std::isfinite(reward)) {
    throw std::invalid_argument("ReplayBuffer::add: non-finite transition refused");
  }
  auto col = data_.col(next_);
  col.segment(0, obs_dim_) = obs.cast<S>();
  col.segment(act_row_, act_dim_) = action.cast<S>();
  col.segment(next_row_, obs_dim_) = next_obs.cast<S>();
  col[reward_row_] = static_cast<S>(reward);
  col[done_row_] = done ? S(1) : S(0);
  next_ = (next_ + 1) % capacity();
  if (size_ < capacity()) ++size_;
}

template <typename S>
void ReplayBuffer<S>::get(Eigen::Index i, Eigen::VectorXd* obs, Eigen::VectorXd* action, double* reward,
                          Eigen::VectorXd* next_obs, bool* done) const {
  if (i < 0 || i >= size_) throw std::out_of_range("ReplayBuffer::get: " + std::to_string(i) + " of " + std::to_string(size_));
  const auto col = data_.col((next_ - size_ + i + capacity()) % capacity());
  *obs = col.segment(0, obs_dim_).template cast<double>();
  *action = col.segment(act_row_, act_dim_).template cast<double>();
  *next_obs = col.segment(next_row_, obs_dim_).template cast<double>();
  *reward = static_cast<double>(col[reward_row_]);
  *done = col[done_row_] != S(0);
}

template <typename S>
void ReplayBuffer<S>::sample(Eigen::Index n, Rng& rng, Batch& batch) const {
  if (size_ == 0) throw std::logic_error("ReplayBuffer::sample: the buffer is empty");
  batch.obs.resize(obs_dim_, n);
  batch.action.resize(act_dim_, n);
  batch.next_obs.resize(obs_dim_, n);
  batch.reward.resize(n);
  batch.done.resize(n);
  // Draw every index first and prefetch every cache line of the columns: a large buffer does not
  // fit in cache and the gather would otherwise wait on each miss in turn.
  indices_.resize(n);
  const Eigen::Index bytes = data_.rows() * static_cast<Eigen::Index>(sizeof(S));
  for (Eigen::Index j = 0; j < n; ++j) {
    indices_[j] = static_cast<Eigen::Index>(rng.uniformInt(static_cast<std::uint64_t>(size_)));
    const char* col = reinterpret_cast<const char*>(data_.col(indices_[j]).data());
    for (Eigen::Index b = 0; b < bytes; b += 64) __builtin_prefetch(col + b);
    __builtin_prefetch(col + bytes - 1);
  }
  for (Eigen::Index j = 0; j < n; ++j) {
    const auto col = data_.col(indices_[j]);
    batch.obs.col(j) = col.segment(0, obs_dim_);
    batch.action.col(j) = col.segment(act_row_, act_dim_);
    batch.next_obs.col(j) = col.segment(next_row_, obs_dim_);
    batch.reward[j] = col[reward_row_];
    batch.done[j] = col[done_row_];
  }
}

template <typename S>
void ReplayBuffer<S>::save(BinaryWriter& w) const {
  w.put(static_cast<std::int64_t>(obs_dim_));
  w.put(static_cast<std::int64_t>(act_dim_));
  w.put(static_cast<std::int64_t>(capacity()));
  w.put(static_cast<std::int64_t>(size_));
  w.put(static_cast<std::int64_t>(next_));
  // The filled columns only (the ring fills from column 0, so they are the first size_), field by
  // field as the file has always held them: all observations, all actions, and so on.
  const Eigen::Index n = size_;
  const auto put = [&](Eigen::Index row, Eigen::Index rows) {
    const Matrix field = data_.block(row, 0, rows, n);
    w.putArray(field.data(), static_cast<std::uint64_t>(field.size()));
  };
  put(0, obs_dim_);
  put(act_row_, act_dim_);
  put(next_row_, obs_dim_);
  put(reward_row_, 1);
  put(done_row_, 1);
}

template <typename S>
void ReplayBuffer<S>::load(BinaryReader& r) {
  const auto obs_dim = r.get<std::int64_t>("the replay buffer's shape");
  const auto act_dim = r.get<std::int64_t>("the replay buffer's shape");
  const auto capacity = r.get<std::int64_t>("the replay buffer's shape");
  const auto size = r.get<std::int64_t>("the replay buffer's size");
  const auto next = r.get<std::int64_t>("the replay buffer's position");
  if (obs_dim != obs_dim_ || act_dim != act_dim_ || capacity != this->capacity()) {
    r.fail("holds a replay buffer of obs " + std::to_string(obs_dim) + ", action " + std::to_string(act_dim) +
           ", capacity " + std::to_string(capacity) + "; this one is " + std::to_string(obs_dim_) + ", " +
           std::to_string(act_dim_) + ", " + std::to_string(this->capacity()));
  }
  if (size < 0 || size > capacity || next < 0 || next >= capacity || (size < capacity && next != size)) {
    r.fail("is corrupted (replay buffer size " + std::to_string(size) + ", position " + std::to_string(next) + ")");
  }
  const std::vector<S> obs = r.getArray<S>("the replay buffer's observations", size * obs_dim);
  const std::vector<S> action = r.getArray<S>("the replay buffer's actions", size * act_dim);
  const std::vector<S> next_obs = r.getArray<S>("the replay buffer's next observations", size * obs_dim);
  const std::vector<S> reward = r.getArray<S>("the replay buffer's rewards", size);
  const std::vector<S> done = r.getArray<S>("the replay buffer's done flags", size);
  const auto set = [&](Eigen::Index row, Eigen::Index rows, const std::vector<S>& field) {
    data_.block(row, 0, rows, size) = Eigen::Map<const Matrix>(field.data(), rows, size);
  };
  set(0, obs_dim_, obs);
  set(act_row_, act_dim_, action);
  set(next_row_, obs_dim_, next_obs);
  set(reward_row_, 1, reward);
  set(done_row_, 1, done);
  size_ = size;
  next_ = next;
}

template class ReplayBuffer<float>;
template class ReplayBuffer<double>;

}  // namespace asc_fish

#pragma once
// ReplayBuffer: a ring of transitions (s, a, r, s', done), sampled uniformly with replacement into
// column-major batches (one sample per column, the layout the networks take). Each transition is
// stored as one contiguous column [s | a | s' | r | done]: a sampled transition is then a few
// adjacent cache lines on one page, where five separate arrays cost five cache and TLB misses
// (the gather was 14 % of the fish's gradient step, most of it waiting on those misses).
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "asc_fish/core/util/binary_io.h"
#include "asc_fish/core/util/random.h"

namespace asc_fish {

template <typename S>
class ReplayBuffer {
 public:
  using Matrix = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
  using RowVector = Eigen::Matrix<S, 1, Eigen::Dynamic>;

  struct Batch {
    Matrix obs;       // obs_dim x n
    Matrix action;    // act_dim x n
    RowVector reward;
    Matrix next_obs;  // obs_dim x n
    RowVector done;   // 1 where s' is terminal (no bootstrap), else 0
  };

  ReplayBuffer() = default;
  // Throws std::invalid_argument for a size < 1.
  ReplayBuffer(int obs_dim, int act_dim, Eigen::Index capacity);

  // Throws std::invalid_argument on wrong sizes or a non-finite entry (it would poison every
  // batch that samples it).
  void add(const Eigen::Ref<const Eigen::VectorXd>& obs, const Eigen::Ref<const Eigen::VectorXd>& action,
           double reward, const Eigen::Ref<const Eigen::VectorXd>& next_obs, bool done);

  // Fills batch with n transitions drawn uniformly; the buffer must not be empty.
  void sample(Eigen::Index n, Rng& rng, Batch& batch) const;

  // Transition i of the stored ones, oldest first (0 <= i < size()), as add() took it (in S).
  void get(Eigen::Index i, Eigen::VectorXd* obs, Eigen::VectorXd* action, double* reward, Eigen::VectorXd* next_obs,
           bool* done) const;

  Eigen::Index size() const { return size_; }
  Eigen::Index capacity() const { return data_.cols(); }
  void clear() { size_ = next_ = 0; }
  // The stored transitions and the ring's position (a checkpoint); load() throws on another
  // shape or capacity, unchanged.
  void save(BinaryWriter& w) const;
  void load(BinaryReader& r);

 private:
  // Rows of a transition's column in data_: s at 0, a at act_row_, s' at next_row_, then r, done.
  int obs_dim_ = 0, act_dim_ = 0;
  Eigen::Index act_row_ = 0, next_row_ = 0, reward_row_ = 0, done_row_ = 0;
  Matrix data_;
  Eigen::Index size_ = 0;
  Eigen::Index next_ = 0;
  mutable std::vector<Eigen::Index> indices_;  // sample()'s workspace
};

extern template class ReplayBuffer<float>;
extern template class ReplayBuffer<double>;

}  // namespace asc_fish

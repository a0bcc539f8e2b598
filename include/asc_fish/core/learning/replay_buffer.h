#pragma once
// ReplayBuffer: a ring of transitions (s, a, r, s', done) stored column-major, so a sampled batch
// is already in the layout the networks take. Sampling is uniform with replacement.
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

  Eigen::Index size() const { return size_; }
  Eigen::Index capacity() const { return obs_.cols(); }
  void clear() { size_ = next_ = 0; }
  // The stored transitions and the ring's position (a checkpoint); load() throws on another
  // shape or capacity, unchanged.
  void save(BinaryWriter& w) const;
  void load(BinaryReader& r);

 private:
  Matrix obs_, action_, next_obs_;
  RowVector reward_, done_;
  Eigen::Index size_ = 0;
  Eigen::Index next_ = 0;
  mutable std::vector<Eigen::Index> indices_;  // sample()'s workspace
};

extern template class ReplayBuffer<float>;
extern template class ReplayBuffer<double>;

}  // namespace asc_fish

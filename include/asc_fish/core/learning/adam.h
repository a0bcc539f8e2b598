#pragma once
// Adam (Kingma & Ba 2015) over one flat parameter vector, with bias-corrected moments, as in
// torch.optim.Adam without weight decay.
#include <Eigen/Core>

#include "asc_fish/core/util/binary_io.h"

namespace asc_fish {

struct AdamOptions {
  double lr = 3e-4;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double epsilon = 1e-8;
};

template <typename S>
class Adam {
 public:
  using Vector = Eigen::Matrix<S, Eigen::Dynamic, 1>;

  Adam() = default;
  // Throws std::invalid_argument for a non-positive size or learning rate, or betas outside [0, 1).
  Adam(Eigen::Index size, const AdamOptions& options);

  // params -= lr * m_hat / (sqrt(v_hat) + eps), for the gradient grad of the loss.
  void step(Vector& params, const Vector& grad);
  void reset();

  long steps() const { return t_; }
  // The moments and the step count (a checkpoint); load() throws on another size, unchanged.
  void save(BinaryWriter& w) const;
  void load(BinaryReader& r);
  const AdamOptions& options() const { return options_; }

 private:
  AdamOptions options_;
  Vector m_, v_;
  long t_ = 0;
};

extern template class Adam<float>;
extern template class Adam<double>;

}  // namespace asc_fish

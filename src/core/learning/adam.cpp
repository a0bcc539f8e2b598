#include "asc_fish/core/learning/adam.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace asc_fish {

template <typename S>
Adam<S>::Adam(Eigen::Index size, const AdamOptions& options) : options_(options) {
  if (size < 1) throw std::invalid_argument("Adam: size " + std::to_string(size) + " < 1");
  if (!(options.lr > 0.0) || !std::isfinite(options.lr)) {
    throw std::invalid_argument("Adam: lr " + std::to_string(options.lr) + " must be > 0");
  }
  if (!(options.beta1 >= 0.0 && options.beta1 < 1.0) ||
      !(options.beta2 >= 0.0 && options.beta2 < 1.0)) {
    throw std::invalid_argument("Adam: beta1 and beta2 must be in [0, 1)");
  }
  if (!(options.epsilon > 0.0)) throw std::invalid_argument("Adam: epsilon must be > 0");
  m_ = Vector::Zero(size);
  v_ = Vector::Zero(size);
}

template <typename S>
void Adam<S>::reset() {
  m_.setZero();
  v_.setZero();
  t_ = 0;
}

template <typename S>
void Adam<S>::step(Vector& params, const Vector& grad) {
  if (params.size() != m_.size() || grad.size() != m_.size()) {
    throw std::invalid_argument("Adam::step: " + std::to_string(params.size()) + " parameters, " +
                                std::to_string(grad.size()) + " gradients, optimiser sized " +
                                std::to_string(m_.size()));
  }
  ++t_;
  const S b1 = static_cast<S>(options_.beta1);
  const S b2 = static_cast<S>(options_.beta2);
  m_ = b1 * m_ + (S(1) - b1) * grad;
  v_ = b2 * v_ + (S(1) - b2) * grad.cwiseAbs2();
  const double c1 = 1.0 - std::pow(options_.beta1, static_cast<double>(t_));
  const double c2 = 1.0 - std::pow(options_.beta2, static_cast<double>(t_));
  // The bias corrections folded into the step size and epsilon, as torch does.
  const S step = static_cast<S>(options_.lr / c1);
  const S sqrt_c2 = static_cast<S>(std::sqrt(c2));
  const S eps = static_cast<S>(options_.epsilon);
  params.array() -= step * m_.array() / (v_.array().sqrt() / sqrt_c2 + eps);
}

template <typename S>
void Adam<S>::save(BinaryWriter& w) const {
  w.put(static_cast<std::int64_t>(t_));
  w.putArray(m_.data(), static_cast<std::uint64_t>(m_.size()));
  w.putArray(v_.data(), static_cast<std::uint64_t>(v_.size()));
}

template <typename S>
void Adam<S>::load(BinaryReader& r) {
  const auto t = r.get<std::int64_t>("the optimiser's step count");
  const std::vector<S> m = r.getArray<S>("the optimiser's first moments", m_.size());
  const std::vector<S> v = r.getArray<S>("the optimiser's second moments", v_.size());
  if (t < 0) r.fail("is corrupted (negative optimiser step count)");
  t_ = static_cast<long>(t);
  m_ = Eigen::Map<const Vector>(m.data(), m_.size());
  v_ = Eigen::Map<const Vector>(v.data(), v_.size());
}

template class Adam<float>;
template class Adam<double>;

}  // namespace asc_fish

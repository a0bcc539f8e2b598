#pragma once
// Rng: the one seeded random source of the learners. mt19937_64 is specified bit-for-bit by the
// standard, and the normal transform below is ours, so a seed gives the same run on any libstdc++.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <random>

namespace asc_fish {

class Rng {
 public:
  explicit Rng(std::uint64_t seed = 1) : engine_(seed) {}

  void seed(std::uint64_t s) { engine_.seed(s); }

  // Uniform in [0, 1).
  double uniform() { return static_cast<double>(engine_() >> 11) * (1.0 / 9007199254740992.0); }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Uniform integer in [0, n); n > 0.
  std::uint64_t uniformInt(std::uint64_t n) { return engine_() % n; }

  double normal() {
    // Box-Muller; 1 - u keeps the logarithm's argument in (0, 1].
    const double u1 = 1.0 - uniform();
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

  // Fills m with independent standard normals. The uniforms are drawn one by one, the transform
  // is done on whole arrays so Eigen vectorises log/sqrt/cos (the learners draw thousands a step).
  template <typename Derived>
  void fillNormal(Eigen::MatrixBase<Derived>& m) {
    using S = typename Derived::Scalar;
    const Eigen::Index n = m.size();
    u1_.resize(n);
    u2_.resize(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      u1_[i] = 1.0 - uniform();
      u2_[i] = uniform();
    }
    u1_ = (-2.0 * u1_.log()).sqrt() * (6.283185307179586 * u2_).cos();
    const Eigen::Index rows = m.rows();
    for (Eigen::Index j = 0; j < m.cols(); ++j) {
      m.col(j) = u1_.segment(j * rows, rows).matrix().template cast<S>();
    }
  }

 private:
  std::mt19937_64 engine_;
  Eigen::ArrayXd u1_, u2_;
};

}  // namespace asc_fish

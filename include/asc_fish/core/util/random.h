#pragma once
// Rng: the one seeded random source of the learners. mt19937_64 is specified bit-for-bit by the
// standard, and the normal transform below is ours, so a seed gives the same run on any libstdc++.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <random>
#include <sstream>
#include <string>
#include <type_traits>

namespace asc_fish {

class Rng {
 public:
  explicit Rng(std::uint64_t seed = 1) : engine_(seed) {}

  void seed(std::uint64_t s) { engine_.seed(s); }
  // The engine's state as text (the standard's own format), for a checkpoint. setState() returns
  // false, unchanged, on text that is not such a state.
  std::string state() const {
    std::ostringstream o;
    o << engine_;
    return o.str();
  }
  bool setState(const std::string& text) {
    std::istringstream in(text);
    std::mt19937_64 e;
    in >> e;
    if (in.fail()) return false;
    engine_ = e;
    return true;
  }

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
  // is done on whole arrays of m's scalar type so Eigen vectorises log/sqrt/cos (the learners
  // draw thousands a step).
  template <typename Derived>
  void fillNormal(Eigen::MatrixBase<Derived>& m) {
    using S = typename Derived::Scalar;
    using Array = Eigen::Array<S, Eigen::Dynamic, 1>;
    const Eigen::Index n = m.size();
    Array& u1 = workspace<S>().u1;
    Array& u2 = workspace<S>().u2;
    u1.resize(n);
    u2.resize(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      // 1 - u is in (0, 1], and stays > 0 when rounded to float.
      u1[i] = static_cast<S>(1.0 - uniform());
      u2[i] = static_cast<S>(uniform());
    }
    u1 = (S(-2) * u1.log()).sqrt() * (S(6.283185307179586) * u2).cos();
    const Eigen::Index rows = m.rows();
    for (Eigen::Index j = 0; j < m.cols(); ++j) m.col(j) = u1.segment(j * rows, rows).matrix();
  }

 private:
  template <typename S>
  struct Workspace {
    Eigen::Array<S, Eigen::Dynamic, 1> u1, u2;
  };
  template <typename S>
  Workspace<S>& workspace() {
    if constexpr (std::is_same_v<S, float>) {
      return float_work_;
    } else {
      return double_work_;
    }
  }

  std::mt19937_64 engine_;
  Workspace<float> float_work_;
  Workspace<double> double_work_;
};

}  // namespace asc_fish

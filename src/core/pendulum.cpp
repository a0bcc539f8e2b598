#include "asc_fish/core/pendulum.h"

#include <algorithm>
#include <cmath>

namespace asc_fish {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kG = 10.0, kMass = 1.0, kLength = 1.0;

double wrap(double a) { return std::fmod(std::fmod(a + kPi, 2.0 * kPi) + 2.0 * kPi, 2.0 * kPi) - kPi; }
}  // namespace

void Pendulum::reset(Rng& rng) { reset(rng.uniform(-kPi, kPi), rng.uniform(-1.0, 1.0)); }

void Pendulum::reset(double theta, double theta_dot) {
  theta_ = theta;
  theta_dot_ = theta_dot;
}

double Pendulum::step(double u) {
  u = std::clamp(u, -kMaxTorque, kMaxTorque);
  const double th = wrap(theta_);
  const double reward = -(th * th + 0.1 * theta_dot_ * theta_dot_ + 0.001 * u * u);
  // Semi-implicit Euler, as gym: the new velocity moves the angle.
  theta_dot_ += (3.0 * kG / (2.0 * kLength) * std::sin(theta_) + 3.0 / (kMass * kLength * kLength) * u) * kDt;
  theta_dot_ = std::clamp(theta_dot_, -kMaxSpeed, kMaxSpeed);
  theta_ += theta_dot_ * kDt;
  return reward;
}

Eigen::VectorXd Pendulum::observation() const {
  Eigen::VectorXd o(kObsDim);
  o << std::cos(theta_), std::sin(theta_), theta_dot_;
  return o;
}

}  // namespace asc_fish

#include "support/pendulum.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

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

namespace {
void checkPendulumCompensator(const Compensator& c) {
  if (c.obsDim() != Pendulum::kObsDim || c.actDim() != 1) {
    throw std::invalid_argument("pendulum: the compensator must take 3 observations and 1 action");
  }
}
}  // namespace

double trainOnPendulum(Compensator& c, long steps, std::uint64_t seed) {
  checkPendulumCompensator(c);
  Rng rng(seed);
  Pendulum p;
  p.reset(rng);
  Eigen::VectorXd obs = p.observation();
  double episode_return = 0.0, late_sum = 0.0;
  int late_episodes = 0;
  for (long t = 1; t <= steps; ++t) {
    const Eigen::VectorXd a = c.act(obs, false);
    const double r = p.step(a[0]);
    const Eigen::VectorXd next = p.observation();
    c.observe(obs, a, r, next, false);
    c.update();
    episode_return += r;
    obs = next;
    if (t % Pendulum::kEpisodeSteps == 0) {
      if (t > steps - steps / 5) {
        late_sum += episode_return;
        ++late_episodes;
      }
      episode_return = 0.0;
      p.reset(rng);
      obs = p.observation();
    }
  }
  return late_episodes > 0 ? late_sum / late_episodes : episode_return;
}

double evaluateOnPendulum(Compensator& c, int episodes, std::uint64_t seed) {
  checkPendulumCompensator(c);
  Rng rng(seed);
  Pendulum p;
  double total = 0.0;
  for (int e = 0; e < episodes; ++e) {
    p.reset(rng);
    for (int t = 0; t < Pendulum::kEpisodeSteps; ++t) total += p.step(c.act(p.observation(), true)[0]);
  }
  return total / episodes;
}

}  // namespace asc_fish

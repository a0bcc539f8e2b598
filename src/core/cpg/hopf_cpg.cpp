#include "asc_fish/core/cpg/hopf_cpg.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace asc_fish {
namespace {

constexpr double kTwoPi = 2.0 * 3.14159265358979323846;
// A radius is never allowed to reach exactly zero: the Hopf origin is a fixed point it could not
// leave when the amplitude is raised again.
constexpr double kMinRadius = 1e-9;

void checkOptions(const HopfCpg::Options& o) {
  auto positive = [](double v, const char* name) {
    if (!std::isfinite(v) || v <= 0.0) {
      throw std::invalid_argument(std::string("HopfCpg option ") + name + " = " +
                                  std::to_string(v) + " must be finite and > 0");
    }
  };
  positive(o.convergence_rate, "convergence_rate");
  positive(o.coupling, "coupling");
  positive(o.offset_rate, "offset_rate");
  positive(o.amplitude_floor, "amplitude_floor");
  positive(o.start_radius_fraction, "start_radius_fraction");
  positive(o.max_substep, "max_substep");
}

// Exact solution of r' = g (A^2 - r^2) r over dt, in u = r^2 (a logistic equation).
double advanceRadius(double r0, double amplitude, double gain, double dt) {
  const double u0 = r0 * r0;
  const double a2 = amplitude * amplitude;
  double u;
  if (a2 < 1e-14) {
    u = u0 / (1.0 + 2.0 * gain * u0 * dt);
  } else {
    const double e = std::exp(-2.0 * gain * a2 * dt);
    u = a2 * u0 / (u0 + (a2 - u0) * e);
  }
  return std::max(std::sqrt(u), kMinRadius);
}

}  // namespace

HopfCpg::HopfCpg(const CpgParams& params) : HopfCpg(params, Options{}) {}

HopfCpg::HopfCpg(const CpgParams& params, const Options& options) : options_(options) {
  checkOptions(options_);
  params.validate();
  params_ = params;
  reset();
}

void HopfCpg::setParams(const CpgParams& params) {
  params.validate();
  params_ = params;
}

void HopfCpg::setStartPhases() {
  psi_ = 0.0;
  theta_(0) = params_.phase(0);
  for (int i = 1; i < kNumJoints; ++i) theta_(i) = theta_(i - 1) - params_.phase(i);
}

void HopfCpg::reset() {
  time_ = 0.0;
  setStartPhases();
  o_.setZero();
  for (int i = 0; i < kNumJoints; ++i) {
    r_(i) = std::max(options_.start_radius_fraction * params_.amplitude(i), 1e-4);
  }
}

void HopfCpg::setState(const State& s) {
  if (!std::isfinite(s.time) || !std::isfinite(s.psi) || !s.r.allFinite() || !s.theta.allFinite() ||
      !s.o.allFinite()) {
    throw std::invalid_argument("HopfCpg::setState: the state is not finite");
  }
  if ((s.r.array() <= 0.0).any()) throw std::invalid_argument("HopfCpg::setState: a radius is <= 0");
  time_ = s.time;
  r_ = s.r;
  theta_ = s.theta;
  o_ = s.o;
  psi_ = s.psi;
}

void HopfCpg::resetOnCycle() {
  time_ = 0.0;
  setStartPhases();
  o_ = params_.offset;
  for (int i = 0; i < kNumJoints; ++i) r_(i) = std::max(params_.amplitude(i), kMinRadius);
}

HopfCpg::PhaseState HopfCpg::phaseRate(const PhaseState& s) const {
  const double k = options_.coupling;
  const JointVector& phi = params_.phase;
  PhaseState d;
  for (int i = 0; i < kNumJoints; ++i) {
    double rate = kTwoPi * params_.frequency(i);
    if (i == 0) rate += k * std::sin(s(kNumJoints) + phi(0) - s(0));
    if (i > 0) rate += k * std::sin(s(i - 1) - phi(i) - s(i));
    if (i + 1 < kNumJoints) rate += k * std::sin(s(i + 1) + phi(i + 1) - s(i));
    d(i) = rate;
  }
  d(kNumJoints) = kTwoPi * params_.frequency(0);
  return d;
}

JointVector HopfCpg::step(double dt) {
  if (!std::isfinite(dt) || dt <= 0.0) {
    throw std::invalid_argument("HopfCpg::step: dt = " + std::to_string(dt) +
                                " must be finite and > 0");
  }
  for (int i = 0; i < kNumJoints; ++i) {
    const double a = params_.amplitude(i);
    const double scale = std::max(a, options_.amplitude_floor);
    r_(i) = advanceRadius(r_(i), a, options_.convergence_rate / (scale * scale), dt);
    o_(i) = params_.offset(i) + (o_(i) - params_.offset(i)) * std::exp(-options_.offset_rate * dt);
  }

  PhaseState s;
  s << theta_, psi_;
  const int n = static_cast<int>(std::ceil(dt / options_.max_substep - 1e-9));
  const double h = dt / std::max(n, 1);
  for (int k = 0; k < std::max(n, 1); ++k) {
    const PhaseState k1 = phaseRate(s);
    const PhaseState k2 = phaseRate(s + 0.5 * h * k1);
    const PhaseState k3 = phaseRate(s + 0.5 * h * k2);
    const PhaseState k4 = phaseRate(s + h * k3);
    s += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  // Shift every phase by the same whole number of turns so they stay small over long runs.
  const double turns = std::floor(s(kNumJoints) / kTwoPi);
  s.array() -= turns * kTwoPi;
  theta_ = s.head<kNumJoints>();
  psi_ = s(kNumJoints);
  time_ += dt;
  return output();
}

JointVector HopfCpg::output() const {
  JointVector q;
  for (int i = 0; i < kNumJoints; ++i) q(i) = o_(i) + r_(i) * std::cos(theta_(i));
  return q.cwiseMax(-kJointLimit).cwiseMin(kJointLimit);
}

}  // namespace asc_fish

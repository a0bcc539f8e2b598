#include "asc_fish/core/cpg/cpg_search.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "asc_fish/core/cpg/cpg_params.h"

namespace asc_fish {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kA = CpgParams::kAmplitude * kNumJoints, kF = CpgParams::kFrequency * kNumJoints,
              kP = CpgParams::kPhase * kNumJoints, kO = CpgParams::kOffset * kNumJoints;

Eigen::VectorXd clipped(const Eigen::VectorXd& x) {
  return x.cwiseMax(Eigen::VectorXd(CpgParams::lowerBounds())).cwiseMin(Eigen::VectorXd(CpgParams::upperBounds()));
}

double wrap(double a) { return std::remainder(a, 2.0 * kPi); }

Eigen::VectorXd wave(Eigen::VectorXd x, double f, double lag) {
  for (int j = 0; j < kNumJoints; ++j) x(kF + j) = f;
  for (int j = 1; j < kNumJoints; ++j) x(kP + j) = wrap(lag);
  return clipped(x);
}

double meanAmplitude(const Eigen::VectorXd& x) { return x.segment(kA, kNumJoints).mean(); }
double meanFrequency(const Eigen::VectorXd& x) { return x.segment(kF, kNumJoints).mean(); }
double meanLag(const Eigen::VectorXd& x) { return x.segment(kP + 1, kNumJoints - 1).mean(); }

// Amplitudes m * (1 + slope * (j - 1.5) / 1.5): slope 0 is flat, slope 0.5 grows from 0.5 m at the
// head joint to 1.5 m at the tail (the hand gait's shape).
Eigen::VectorXd profile(Eigen::VectorXd x, double m, double slope) {
  for (int j = 0; j < kNumJoints; ++j) x(kA + j) = m * (1.0 + slope * (j - 1.5) / 1.5);
  return clipped(x);
}

Eigen::VectorXd offsetsScaled(Eigen::VectorXd x, double s) {
  x.segment(kO, kNumJoints) *= s;
  return clipped(x);
}

}  // namespace

std::vector<Eigen::VectorXd> CpgSearch::scanPoints(int stage, const Eigen::VectorXd& initial,
                                                   const Eigen::VectorXd& incumbent, int count) {
  if (initial.size() != kNumCpgParams || incumbent.size() != kNumCpgParams) {
    throw std::invalid_argument("CpgSearch: a CPG vector has 16 entries");
  }
  std::vector<Eigen::VectorXd> pts;
  const Eigen::VectorXd& b = incumbent;
  // The amplitude scale of the initial gait, kept within what swims forwards at all: measured on
  // task 1 at 1 Hz and a 0.93 rad lag, amplitudes 0.075-0.225 rad (mean 0.15) swim *backwards*
  // at -0.08 m/s, 0.1-0.3 rad (mean 0.19) forwards at 0.07 m/s, 0.2-0.5 rad at 0.16 m/s; and
  // 0.5 rad on every joint wastes energy (config/cpg_poor_gait.yaml).
  const double m = std::clamp(meanAmplitude(initial), 0.3, 0.4);
  if (stage == 0) {
    // The initial point first (nothing is known about it yet), then a frequency x lag grid of
    // travelling waves with a tail-growing amplitude profile of the initial's scale and no offsets
    // (measured: with a random gait's own amplitudes, e.g. 0.013 rad on the tail, and offsets,
    // no point of the grid swam forwards). Grid: 0.6-1.8 Hz (slower or faster never came close to
    // the task speeds), lags -0.4..1.6 rad per joint; a negative lag is a backward wave, in the grid
    // so that the scan, not the grid, says which way swims.
    pts.push_back(b);
    const int rest = count - 1;
    const int nf = std::max(1, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(rest)))));
    const int nl = std::max(1, (rest + nf - 1) / nf);
    const Eigen::VectorXd base = offsetsScaled(profile(initial, m, 0.5), 0.0);
    for (int i = 0; i < nf; ++i) {
      for (int k = 0; k < nl; ++k) {
        const double f = nf == 1 ? 1.1 : 0.6 + 1.2 * i / (nf - 1);
        const double lag = nl == 1 ? 0.8 : -0.4 + 2.0 * k / (nl - 1);
        pts.push_back(wave(base, f, lag));
      }
    }
  } else if (stage == 1) {
    // The incumbent's wave with the initial gait's own amplitudes and offsets back in, or other
    // amplitude profiles and offset scales; then joint1's phase (the heading of the first strokes).
    Eigen::VectorXd own_amplitudes = b;
    own_amplitudes.segment(kA, kNumJoints) = initial.segment(kA, kNumJoints);
    const std::vector<Eigen::VectorXd> shapes = {own_amplitudes, profile(b, m, 0.5), profile(b, 0.7 * m, 0.5),
                                                 profile(b, 1.3 * m, 0.5)};
    for (double s : {1.0, 0.5, 0.0}) {
      for (const Eigen::VectorXd& shape : shapes) {
        Eigen::VectorXd x = shape;
        x.segment(kO, kNumJoints) = s * initial.segment(kO, kNumJoints);
        pts.push_back(clipped(x));
      }
    }
    for (double p : {-0.5 * kPi, 0.0, 0.5 * kPi, kPi}) {
      Eigen::VectorXd x = b;
      x(kP) = wrap(b(kP) + p + 0.25 * kPi);
      pts.push_back(clipped(x));
    }
    pts.push_back(profile(b, m, 0.0));
  } else if (stage == 2) {
    const double f = meanFrequency(b), lag = meanLag(b);
    for (double fs : {0.85, 1.0, 1.18}) {
      for (double dl : {-0.3, 0.0, 0.3}) {
        if (fs == 1.0 && dl == 0.0) continue;
        pts.push_back(wave(b, f * fs, lag + dl));
      }
    }
    for (double s : {0.7, 0.85, 1.2}) {
      Eigen::VectorXd x = b;
      x.segment(kA, kNumJoints) *= s;
      pts.push_back(clipped(x));
    }
    for (double d : {-0.06, -0.03, 0.03, 0.06}) {
      Eigen::VectorXd x = b;
      x.segment(kO, kNumJoints).array() += d;
      pts.push_back(clipped(x));
    }
    for (double d : {-0.4, 0.4}) {
      Eigen::VectorXd x = b;
      x(kP) = wrap(b(kP) + d);
      pts.push_back(clipped(x));
    }
  } else {
    throw std::invalid_argument("CpgSearch: scan stage " + std::to_string(stage) + " does not exist");
  }
  // Sized to the batch: cut, or padded with the incumbent (a repeat costs an episode, no harm).
  pts.resize(static_cast<std::size_t>(std::max(count, 0)), b);
  if (static_cast<int>(pts.size()) > count) pts.resize(count);
  return pts;
}

CpgSearch::CpgSearch(const Eigen::VectorXd& initial, const EvolutionStrategy::Options& es, int scan_stages)
    : options_(es), scan_stages_(scan_stages), initial_(initial), best_(initial), best_fitness_(-std::numeric_limits<double>::infinity()) {
  if (scan_stages < 0 || scan_stages > kScanStages) {
    throw std::invalid_argument("CpgSearch: scan_stages = " + std::to_string(scan_stages) + " must be in [0, " +
                                std::to_string(kScanStages) + "]");
  }
  CpgParams::fromVector(initial);  // refuses a vector outside the box, naming the parameter
  if (scan_stages_ == 0) {
    es_ = std::make_unique<EvolutionStrategy>(initial, CpgParams::lowerBounds(), CpgParams::upperBounds(), options_);
  }
}

CpgSearch::~CpgSearch() = default;

long CpgSearch::episodesPerGeneration() const { return options_.population + (options_.evaluate_mean ? 1 : 0); }

Eigen::VectorXd CpgSearch::mean() const { return es_ ? es_->mean() : best_; }

const std::vector<Eigen::VectorXd>& CpgSearch::ask() {
  if (asked_) return batch_;
  if (scanning()) {
    batch_ = scanPoints(stage_, initial_, best_, static_cast<int>(episodesPerGeneration()));
  } else {
    batch_ = es_->ask();
    if (options_.evaluate_mean) batch_.push_back(es_->mean());
  }
  asked_ = true;
  return batch_;
}

void CpgSearch::tell(const std::vector<double>& fitness) {
  if (!asked_) throw std::invalid_argument("CpgSearch: tell() without ask()");
  if (fitness.size() != batch_.size()) {
    throw std::invalid_argument("CpgSearch: tell() got " + std::to_string(fitness.size()) + " values for " +
                                std::to_string(batch_.size()) + " points");
  }
  const std::size_t n = scanning() ? batch_.size() : static_cast<std::size_t>(options_.population);
  double sum = 0.0, top = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < fitness.size(); ++i) {
    if (!std::isfinite(fitness[i])) {
      throw std::invalid_argument("CpgSearch: fitness of point " + std::to_string(i) + " is not finite");
    }
    // Strictly better only: ties keep the earlier point, so the result does not depend on order.
    if (fitness[i] > best_fitness_) {
      best_fitness_ = fitness[i];
      best_ = batch_[i];
    }
    if (i < n) {
      sum += fitness[i];
      top = std::max(top, fitness[i]);
    }
  }
  last_mean_ = sum / static_cast<double>(n);
  last_best_ = top;
  if (scanning()) {
    ++stage_;
    if (!scanning()) {
      es_ = std::make_unique<EvolutionStrategy>(best_, CpgParams::lowerBounds(), CpgParams::upperBounds(), options_);
    }
  } else {
    es_->tell(std::vector<double>(fitness.begin(), fitness.begin() + options_.population));
  }
  ++generation_;
  asked_ = false;
}

}  // namespace asc_fish

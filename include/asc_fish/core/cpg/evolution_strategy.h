#pragma once
// EvolutionStrategy: the global module's optimiser (paper eq. 3-4).
//
// It keeps the mean theta of a Gaussian search distribution N(theta, sigma^2 I) and climbs the
// gradient of the smoothed objective E[F(theta + sigma eps)], estimated (eq. 4) as
//   g = 1 / (n sigma) * sum_i u_i eps_i
// over n perturbations. Mirrored sampling draws n/2 directions and evaluates theta +- sigma eps_k;
// u_i is F_i itself or, with rank shaping, its centred rank in [-0.5, 0.5]. The mean moves by Adam
// (ascent) on g, with optional decoupled weight decay, and is clipped to the box.
// Work happens in a normalised space: z = (x - centre) / half_width, the box is [-1, 1]^d, and
// sigma, the learning rate and the weight decay (which pulls towards the box centre) are in these
// units, so one setting suits parameters of different scales (radians, hertz).
// Determinism: perturbation k of generation g comes from its own RNG seeded by (seed, g, k), every
// evaluation writes its own slot, and reductions run in index order, so results are bit-identical
// for any thread count.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "asc_fish/core/util/thread_pool.h"

namespace asc_fish {

class EvolutionStrategy {
 public:
  struct Options {
    int population = 16;          // evaluations per generation; even when mirrored
    double sigma = 0.05;          // perturbation std dev (normalised units)
    double learning_rate = 0.05;  // Adam step size (normalised units)
    double adam_beta1 = 0.9;
    double adam_beta2 = 0.999;
    double adam_epsilon = 1e-8;
    double weight_decay = 0.0;    // >= 0; z *= 1 - learning_rate * weight_decay each update
    double sigma_decay = 1.0;     // sigma *= sigma_decay after each generation, down to sigma_min
    double sigma_min = 0.0;
    double learning_rate_decay = 1.0;  // likewise for the learning rate
    bool mirrored = true;         // antithetic pairs (+eps, -eps)
    bool rank_shaping = true;     // centred ranks instead of raw fitness
    bool evaluate_mean = true;    // optimize(): also evaluate the mean each generation
    std::uint64_t seed = 1;
    int threads = 1;              // evaluation threads for optimize()
  };

  // Fitness of a parameter vector (higher is better). `index` is the evaluation's number since the
  // ES was created, identical for any thread count (seed stochastic evaluations with it); `worker`
  // in [0, threads) says which thread runs it (for per-thread resources). Must be thread-safe
  // across workers and return a finite value.
  using FitnessFn =
      std::function<double(const Eigen::VectorXd& params, std::uint64_t index, int worker)>;

  struct GenerationStats {
    int generation = 0;               // 1 for the first completed generation
    std::uint64_t evaluations = 0;    // total so far
    double best_fitness = 0.0;        // best of this generation's population
    double mean_fitness = 0.0;        // average of this generation's population
    double mean_params_fitness = 0.0; // fitness of the mean before the update (evaluate_mean)
    double best_ever_fitness = 0.0;
    double sigma = 0.0;
    double learning_rate = 0.0;
  };
  using ProgressFn = std::function<void(const GenerationStats&)>;

  // lower/upper: finite, same size, lower < upper; initial inside (std::invalid_argument otherwise).
  EvolutionStrategy(const Eigen::VectorXd& initial, const Eigen::VectorXd& lower,
                    const Eigen::VectorXd& upper, const Options& options);
  ~EvolutionStrategy();

  // The perturbed candidates of the current generation (parameter space, clipped to the box), in
  // slot order: mirrored pairs are slots 2k (+eps_k) and 2k+1 (-eps_k).
  const std::vector<Eigen::VectorXd>& ask();
  // Fitness of each candidate of ask(), in slot order; all finite. Updates the mean.
  void tell(const std::vector<double>& fitness);

  // Runs `generations` generations, evaluating in the pool, and returns the best parameters ever
  // evaluated (candidate or mean).
  Eigen::VectorXd optimize(const FitnessFn& fitness, int generations,
                           const ProgressFn& progress = nullptr);

  Eigen::VectorXd mean() const;            // parameter space
  const Eigen::VectorXd& normalisedMean() const { return z_; }
  // Gradient estimate of the last tell(), normalised space (before Adam and weight decay).
  const Eigen::VectorXd& lastGradient() const { return gradient_; }
  const Eigen::VectorXd& best() const { return best_; }
  double bestFitness() const { return best_fitness_; }
  int generation() const { return generation_; }
  std::uint64_t evaluations() const { return evaluations_; }
  double sigma() const { return sigma_; }
  const Options& options() const { return options_; }
  int dimension() const { return static_cast<int>(z_.size()); }

  // The standard normal direction eps_k of generation g for a given seed (what ask() uses; mirrored
  // candidate 2k is mean + sigma * eps_k). Lets a node reproduce the ES perturbations.
  static Eigen::VectorXd perturbationNoise(std::uint64_t seed, std::uint64_t generation,
                                           std::uint64_t k, int dimension);

  Eigen::VectorXd toParams(const Eigen::VectorXd& z) const;
  Eigen::VectorXd toNormalised(const Eigen::VectorXd& x) const;

 private:
  Eigen::VectorXd noise(int k) const;
  void record(const Eigen::VectorXd& params, double fitness);
  void update(const std::vector<double>& fitness);

  Options options_;
  Eigen::VectorXd centre_, half_width_;
  Eigen::VectorXd z_, gradient_, adam_m_, adam_v_;
  std::vector<Eigen::VectorXd> eps_, candidates_;
  bool asked_ = false;
  int generation_ = 0;
  std::uint64_t evaluations_ = 0;
  double sigma_, learning_rate_;
  Eigen::VectorXd best_;
  double best_fitness_;
  double last_population_best_ = 0.0, last_population_mean_ = 0.0;
  std::unique_ptr<ThreadPool> pool_;
};

}  // namespace asc_fish

#include "asc_fish/core/cpg/evolution_strategy.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

namespace asc_fish {
namespace {

std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// A small counter-based normal generator: its stream depends only on the seed words, and it is the
// same on every platform (std::normal_distribution is not specified bit for bit).
class NormalStream {
 public:
  NormalStream(std::uint64_t a, std::uint64_t b, std::uint64_t c) {
    state_ = a;
    state_ = splitmix64(state_) ^ b;
    state_ = splitmix64(state_) ^ c;
    splitmix64(state_);
  }
  double next() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    // Box-Muller on two uniforms in (0, 1].
    const double u1 = (static_cast<double>(splitmix64(state_) >> 11) + 1.0) * 0x1.0p-53;
    const double u2 = static_cast<double>(splitmix64(state_) >> 11) * 0x1.0p-53;
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 2.0 * 3.14159265358979323846 * u2;
    spare_ = r * std::sin(a);
    has_spare_ = true;
    return r * std::cos(a);
  }

 private:
  std::uint64_t state_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("EvolutionStrategy: " + what);
}

std::string str(double v) { return std::to_string(v); }

// Centred ranks: the worst gets -0.5, the best +0.5, ties share their mean rank.
std::vector<double> centredRanks(const std::vector<double>& f) {
  const int n = static_cast<int>(f.size());
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return f[a] < f[b]; });
  std::vector<double> u(n, 0.0);
  if (n == 1) return u;
  for (int i = 0; i < n;) {
    int j = i;
    while (j + 1 < n && f[order[j + 1]] == f[order[i]]) ++j;
    const double rank = 0.5 * (i + j);
    for (int k = i; k <= j; ++k) u[order[k]] = rank / (n - 1) - 0.5;
    i = j + 1;
  }
  return u;
}

}  // namespace

EvolutionStrategy::EvolutionStrategy(const Eigen::VectorXd& initial, const Eigen::VectorXd& lower,
                                     const Eigen::VectorXd& upper, const Options& options)
    : options_(options) {
  const Options& o = options_;
  require(initial.size() > 0, "empty parameter vector");
  require(lower.size() == initial.size() && upper.size() == initial.size(),
          "bounds have sizes " + std::to_string(lower.size()) + " and " +
              std::to_string(upper.size()) + ", parameters " + std::to_string(initial.size()));
  for (int i = 0; i < initial.size(); ++i) {
    require(std::isfinite(lower(i)) && std::isfinite(upper(i)) && lower(i) < upper(i),
            "bounds of parameter " + std::to_string(i) + " [" + str(lower(i)) + ", " +
                str(upper(i)) + "] must be finite with lower < upper");
    require(std::isfinite(initial(i)) && initial(i) >= lower(i) && initial(i) <= upper(i),
            "initial parameter " + std::to_string(i) + " = " + str(initial(i)) +
                " is outside its bounds");
  }
  require(o.population >= 2, "population = " + std::to_string(o.population) + " must be >= 2");
  require(!o.mirrored || o.population % 2 == 0,
          "population = " + std::to_string(o.population) + " must be even with mirrored sampling");
  require(std::isfinite(o.sigma) && o.sigma > 0.0, "sigma = " + str(o.sigma) + " must be > 0");
  require(std::isfinite(o.learning_rate) && o.learning_rate > 0.0,
          "learning_rate = " + str(o.learning_rate) + " must be > 0");
  require(o.adam_beta1 >= 0.0 && o.adam_beta1 < 1.0, "adam_beta1 = " + str(o.adam_beta1) + " must be in [0, 1)");
  require(o.adam_beta2 >= 0.0 && o.adam_beta2 < 1.0, "adam_beta2 = " + str(o.adam_beta2) + " must be in [0, 1)");
  require(std::isfinite(o.adam_epsilon) && o.adam_epsilon > 0.0, "adam_epsilon = " + str(o.adam_epsilon) + " must be > 0");
  require(std::isfinite(o.weight_decay) && o.weight_decay >= 0.0,
          "weight_decay = " + str(o.weight_decay) + " must be >= 0");
  require(o.sigma_decay > 0.0 && o.sigma_decay <= 1.0, "sigma_decay = " + str(o.sigma_decay) + " must be in (0, 1]");
  require(o.learning_rate_decay > 0.0 && o.learning_rate_decay <= 1.0,
          "learning_rate_decay = " + str(o.learning_rate_decay) + " must be in (0, 1]");
  require(std::isfinite(o.sigma_min) && o.sigma_min >= 0.0, "sigma_min = " + str(o.sigma_min) + " must be >= 0");
  require(o.threads >= 1, "threads = " + std::to_string(o.threads) + " must be >= 1");

  centre_ = 0.5 * (lower + upper);
  half_width_ = 0.5 * (upper - lower);
  z_ = toNormalised(initial);
  gradient_ = adam_m_ = adam_v_ = Eigen::VectorXd::Zero(initial.size());
  sigma_ = o.sigma;
  learning_rate_ = o.learning_rate;
  best_ = initial;
  best_fitness_ = -std::numeric_limits<double>::infinity();
  pool_ = std::make_unique<ThreadPool>(o.threads);
}

EvolutionStrategy::~EvolutionStrategy() = default;

Eigen::VectorXd EvolutionStrategy::toParams(const Eigen::VectorXd& z) const {
  return centre_ + z.cwiseProduct(half_width_);
}

Eigen::VectorXd EvolutionStrategy::toNormalised(const Eigen::VectorXd& x) const {
  return (x - centre_).cwiseQuotient(half_width_);
}

Eigen::VectorXd EvolutionStrategy::mean() const { return toParams(z_); }

Eigen::VectorXd EvolutionStrategy::perturbationNoise(std::uint64_t seed, std::uint64_t generation,
                                                     std::uint64_t k, int dimension) {
  NormalStream rng(seed, generation, k);
  Eigen::VectorXd e(dimension);
  for (int i = 0; i < e.size(); ++i) e(i) = rng.next();
  return e;
}

Eigen::VectorXd EvolutionStrategy::noise(int k) const {
  return perturbationNoise(options_.seed, static_cast<std::uint64_t>(generation_),
                           static_cast<std::uint64_t>(k), static_cast<int>(z_.size()));
}

const std::vector<Eigen::VectorXd>& EvolutionStrategy::ask() {
  if (asked_) return candidates_;
  const int n = options_.population;
  eps_.assign(n, Eigen::VectorXd());
  candidates_.assign(n, Eigen::VectorXd());
  for (int i = 0; i < n; ++i) {
    if (options_.mirrored) {
      eps_[i] = (i % 2 == 0) ? noise(i / 2) : Eigen::VectorXd(-eps_[i - 1]);
    } else {
      eps_[i] = noise(i);
    }
    // The estimate keeps the drawn eps even where the box clips the candidate: near a bound this
    // biases the step inward, which is what we want there.
    candidates_[i] = toParams((z_ + sigma_ * eps_[i]).cwiseMax(-1.0).cwiseMin(1.0));
  }
  asked_ = true;
  return candidates_;
}

void EvolutionStrategy::record(const Eigen::VectorXd& params, double fitness) {
  if (fitness > best_fitness_) {
    best_fitness_ = fitness;
    best_ = params;
  }
}

void EvolutionStrategy::tell(const std::vector<double>& fitness) {
  require(asked_, "tell() without ask()");
  require(static_cast<int>(fitness.size()) == options_.population,
          "tell() got " + std::to_string(fitness.size()) + " fitness values for a population of " +
              std::to_string(options_.population));
  for (std::size_t i = 0; i < fitness.size(); ++i) {
    require(std::isfinite(fitness[i]),
            "fitness of candidate " + std::to_string(i) + " = " + str(fitness[i]) + " is not finite");
  }
  evaluations_ += fitness.size();
  update(fitness);
}

void EvolutionStrategy::update(const std::vector<double>& fitness) {
  const int n = options_.population;
  double sum = 0.0, top = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    record(candidates_[i], fitness[i]);
    sum += fitness[i];
    top = std::max(top, fitness[i]);
  }
  last_population_best_ = top;
  last_population_mean_ = sum / n;

  const std::vector<double> u = options_.rank_shaping ? centredRanks(fitness) : fitness;
  gradient_.setZero();
  for (int i = 0; i < n; ++i) gradient_ += u[i] * eps_[i];
  gradient_ /= n * sigma_;

  ++generation_;
  const Options& o = options_;
  const Eigen::VectorXd& g = gradient_;
  adam_m_ = o.adam_beta1 * adam_m_ + (1.0 - o.adam_beta1) * g;
  adam_v_ = o.adam_beta2 * adam_v_ + (1.0 - o.adam_beta2) * g.cwiseProduct(g);
  const double c1 = 1.0 - std::pow(o.adam_beta1, generation_);
  const double c2 = 1.0 - std::pow(o.adam_beta2, generation_);
  const Eigen::VectorXd step =
      (adam_m_ / c1).array() / ((adam_v_ / c2).array().sqrt() + o.adam_epsilon);
  // Decoupled weight decay (as in AdamW): through Adam it would be rescaled into a fixed-size step.
  z_ = (z_ * (1.0 - learning_rate_ * o.weight_decay) + learning_rate_ * step)
           .cwiseMax(-1.0)
           .cwiseMin(1.0);
  sigma_ = std::max(sigma_ * o.sigma_decay, std::min(o.sigma_min, sigma_));
  learning_rate_ *= o.learning_rate_decay;
  asked_ = false;
}

Eigen::VectorXd EvolutionStrategy::optimize(const FitnessFn& fitness, int generations,
                                            const ProgressFn& progress) {
  require(static_cast<bool>(fitness), "optimize() needs a fitness function");
  require(generations >= 0, "generations = " + std::to_string(generations) + " must be >= 0");
  for (int g = 0; g < generations; ++g) {
    const std::vector<Eigen::VectorXd>& cand = ask();
    const int n = options_.population;
    const int jobs = n + (options_.evaluate_mean ? 1 : 0);
    const Eigen::VectorXd m = mean();
    std::vector<double> f(jobs, 0.0);
    const std::uint64_t base = evaluations_;
    pool_->parallelFor(jobs, [&](int i, int worker) {
      const Eigen::VectorXd& x = i < n ? cand[i] : m;
      f[i] = fitness(x, base + static_cast<std::uint64_t>(i), worker);
    });
    for (int i = 0; i < jobs; ++i) {
      require(std::isfinite(f[i]), "fitness of evaluation " + std::to_string(base + i) + " = " +
                                       str(f[i]) + " is not finite");
    }
    GenerationStats s;
    if (options_.evaluate_mean) {
      s.mean_params_fitness = f[n];
      record(m, f[n]);
      f.pop_back();
    }
    evaluations_ += jobs;
    update(f);
    s.generation = generation_;
    s.evaluations = evaluations_;
    s.best_fitness = last_population_best_;
    s.mean_fitness = last_population_mean_;
    s.best_ever_fitness = best_fitness_;
    s.sigma = sigma_;
    s.learning_rate = learning_rate_;
    if (progress) progress(s);
  }
  return best_;
}

}  // namespace asc_fish

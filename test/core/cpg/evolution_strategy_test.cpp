// EvolutionStrategy: finds the optimum of standard functions within a stated budget, mirrored sampling
// lowers the variance of the gradient estimate, and the result does not depend on the thread count.
#include "asc_fish/core/cpg/evolution_strategy.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>

namespace asc_fish {
namespace {

using ::testing::HasSubstr;
using Vec = Eigen::VectorXd;

Vec optimumPoint(int d) {
  Vec x(d);
  for (int i = 0; i < d; ++i) x(i) = -3.0 + 6.0 * i / (d - 1);  // spread inside [-5, 5]
  return x;
}

double sphere(const Vec& x, const Vec& opt) { return -(x - opt).squaredNorm(); }

double rosenbrock(const Vec& x) {
  double s = 0.0;
  for (int i = 0; i + 1 < x.size(); ++i) {
    s += 100.0 * std::pow(x(i + 1) - x(i) * x(i), 2) + std::pow(1.0 - x(i), 2);
  }
  return -s;
}

// Population 32, learning rate 0.05; sigma and learning rate both decaying by `decay` per generation.
EvolutionStrategy::Options decayingOptions(double sigma, double decay, std::uint64_t seed) {
  EvolutionStrategy::Options o;
  o.population = 32;
  o.sigma = sigma;
  o.learning_rate = 0.05;
  o.sigma_decay = o.learning_rate_decay = decay;
  o.seed = seed;
  return o;
}

EvolutionStrategy::Options sphereOptions() { return decayingOptions(0.05, 0.985, 7); }

// Budget: 200 generations x (32 + 1) = 6600 evaluations. Tolerance: every coordinate within 0.05
// (1 % of the box width 10 is 0.1) of the optimum.
TEST(EvolutionStrategy, ReachesTheOptimumOfA16DSphere) {
  const int d = 16;
  const Vec opt = optimumPoint(d);
  EvolutionStrategy es(Vec::Zero(d), Vec::Constant(d, -5.0), Vec::Constant(d, 5.0), sphereOptions());
  const Vec best = es.optimize([&](const Vec& x, std::uint64_t, int) { return sphere(x, opt); }, 200);
  EXPECT_EQ(es.evaluations(), 200u * 33u);
  EXPECT_LT((es.mean() - opt).cwiseAbs().maxCoeff(), 0.05);
  EXPECT_LT((best - opt).cwiseAbs().maxCoeff(), 0.05);
  EXPECT_GE(es.bestFitness(), sphere(best, opt));
}

// Rosenbrock in 16-D on [-2, 2]^16, from the origin (f = -15) to the optimum (1, ..., 1) (f = 0).
// Budget: 4000 generations x 33 = 132000 evaluations. Tolerance: f > -0.02 and every coordinate within
// 0.15 of 1 (the valley floor is flat, so coordinates converge last).
TEST(EvolutionStrategy, ReachesTheOptimumOfA16DRosenbrock) {
  const int d = 16;
  EvolutionStrategy es(Vec::Zero(d), Vec::Constant(d, -2.0), Vec::Constant(d, 2.0), decayingOptions(0.02, 0.999, 3));
  const Vec best = es.optimize([](const Vec& x, std::uint64_t, int) { return rosenbrock(x); }, 4000);
  EXPECT_EQ(es.evaluations(), 4000u * 33u);
  EXPECT_GT(rosenbrock(best), -0.02);
  EXPECT_LT((best - Vec::Ones(d)).cwiseAbs().maxCoeff(), 0.15);
}

TEST(EvolutionStrategy, StaysInsideTheBoxWhenTheOptimumIsOutside) {
  const int d = 4;
  const Vec opt = Vec::Constant(d, 9.0);
  EvolutionStrategy es(Vec::Zero(d), Vec::Constant(d, -1.0), Vec::Constant(d, 2.0), sphereOptions());
  es.optimize([&](const Vec& x, std::uint64_t, int) {
    EXPECT_LE(x.maxCoeff(), 2.0);
    EXPECT_GE(x.minCoeff(), -1.0);
    return sphere(x, opt);
  }, 100);
  EXPECT_NEAR(es.mean().minCoeff(), 2.0, 1e-12);
}

struct GradientSpread {
  double bias2 = 0.0;     // |mean estimate - true gradient|^2
  double variance = 0.0;  // E |estimate - mean estimate|^2
  double relative = 0.0;  // variance / |mean estimate|^2 (ranks change the scale of the estimate)
};

// 200 independent gradient estimates at a fixed point of a fixed quadratic, population 16.
// slope scales the linear part: near an optimum (small slope) the curvature dominates the samples.
GradientSpread gradientSpread(bool mirrored, bool rank_shaping, const Vec& truth, double slope = 1.0) {
  const int d = 8, reps = 200;
  Vec a(d), x0(d);
  for (int i = 0; i < d; ++i) {
    a(i) = slope * (1.0 + 0.25 * i);
    x0(i) = slope * (0.3 - 0.05 * i);
  }
  auto f = [&](const Vec& x) { return 10.0 + a.dot(x) - 0.5 * x.squaredNorm(); };
  std::vector<Vec> est;
  for (int r = 0; r < reps; ++r) {
    EvolutionStrategy::Options o;
    o.population = 16;
    o.sigma = 0.1;
    o.mirrored = mirrored;
    o.rank_shaping = rank_shaping;
    o.seed = 1000 + r;
    EvolutionStrategy es(x0, Vec::Constant(d, -1.0), Vec::Constant(d, 1.0), o);  // z == x
    std::vector<double> fit;
    for (const Vec& c : es.ask()) fit.push_back(f(c));
    es.tell(fit);
    est.push_back(es.lastGradient());
  }
  Vec m = Vec::Zero(d);
  for (const Vec& g : est) m += g / reps;
  GradientSpread s;
  for (const Vec& g : est) s.variance += (g - m).squaredNorm() / (reps - 1);
  if (truth.size() == d) s.bias2 = (m - truth).squaredNorm();
  s.relative = s.variance / m.squaredNorm();
  return s;
}

TEST(EvolutionStrategy, MirroredSamplingLowersTheGradientVariance) {
  const int d = 8;
  Vec truth(d);  // grad of the quadratic at x0 (exact for the Gaussian-smoothed quadratic too)
  for (int i = 0; i < d; ++i) truth(i) = (1.0 + 0.25 * i) - (0.3 - 0.05 * i);
  const GradientSpread plain = gradientSpread(false, false, truth);
  const GradientSpread mirrored = gradientSpread(true, false, truth);
  // Eq. 4 is unbiased either way: the average of 200 mirrored estimates sits within a few standard
  // errors of the true gradient.
  EXPECT_LT(mirrored.bias2, 9.0 * mirrored.variance / 200.0);
  // With the raw fitness the constant 10 enters every plain estimate; pairs cancel it.
  EXPECT_LT(mirrored.variance, 0.05 * plain.variance)
      << "plain " << plain.variance << " mirrored " << mirrored.variance;
  // Centred ranks already remove the constant, and far from an optimum mirroring then gains little;
  // near one, where the curvature term dominates the fitness of every sample, pairs share it and
  // mirrored estimates point the right way far more reliably.
  const GradientSpread plainRank = gradientSpread(false, true, Vec(), 0.02);
  const GradientSpread mirroredRank = gradientSpread(true, true, Vec(), 0.02);
  EXPECT_LT(mirroredRank.relative, 0.8 * plainRank.relative)
      << "plain " << plainRank.relative << " mirrored " << mirroredRank.relative;
}

Vec runWithThreads(int threads, std::uint64_t* evaluations, Vec* best) {
  const int d = 16;
  const Vec opt = optimumPoint(d);
  EvolutionStrategy::Options o = sphereOptions();
  o.population = 12;
  o.threads = threads;
  EvolutionStrategy es(Vec::Zero(d), Vec::Constant(d, -5.0), Vec::Constant(d, 5.0), o);
  std::atomic<bool> badWorker{false};
  *best = es.optimize(
      [&](const Vec& x, std::uint64_t index, int worker) {
        if (worker < 0 || worker >= threads) badWorker = true;
        // A stochastic evaluation seeded by its index, like an episode with noise.
        const double noise = std::sin(12.9898 * static_cast<double>(index)) * 0.1;
        return sphere(x, opt) + noise;
      },
      30);
  EXPECT_FALSE(badWorker);
  *evaluations = es.evaluations();
  return es.mean();
}

TEST(EvolutionStrategy, ResultIsBitIdenticalForAnyThreadCount) {
  std::uint64_t e1, e2, e4;
  Vec b1, b2, b4;
  const Vec m1 = runWithThreads(1, &e1, &b1);
  const Vec m2 = runWithThreads(2, &e2, &b2);
  const Vec m4 = runWithThreads(4, &e4, &b4);
  EXPECT_EQ(e1, 30u * 13u);
  EXPECT_EQ(e1, e2);
  EXPECT_EQ(e1, e4);
  for (int i = 0; i < m1.size(); ++i) {
    EXPECT_EQ(m1(i), m2(i)) << i;  // exact, not near
    EXPECT_EQ(m1(i), m4(i)) << i;
    EXPECT_EQ(b1(i), b4(i)) << i;
  }
}

TEST(EvolutionStrategy, SameSeedSameRunDifferentSeedDifferentRun) {
  const int d = 4;
  auto run = [&](std::uint64_t seed) {
    EvolutionStrategy::Options o = sphereOptions();
    o.seed = seed;
    EvolutionStrategy es(Vec::Zero(d), Vec::Constant(d, -5.0), Vec::Constant(d, 5.0), o);
    es.optimize([&](const Vec& x, std::uint64_t, int) { return sphere(x, Vec::Ones(d)); }, 5);
    return es.mean();
  };
  EXPECT_EQ(run(5), run(5));
  EXPECT_NE(run(5), run(6));
}

TEST(EvolutionStrategy, RankShapingIsInvariantToMonotoneTransformsOfTheFitness) {
  const int d = 6;
  auto run = [&](bool transform) {
    EvolutionStrategy es(Vec::Zero(d), Vec::Constant(d, -5.0), Vec::Constant(d, 5.0), sphereOptions());
    es.optimize([&](const Vec& x, std::uint64_t, int) {
      const double f = sphere(x, Vec::Ones(d));
      return transform ? std::exp(0.1 * f) * 50.0 - 3.0 : f;
    }, 10);
    return es.mean();
  };
  EXPECT_EQ(run(false), run(true));
}

TEST(EvolutionStrategy, MirroredCandidatesArePairs) {
  EvolutionStrategy es(Vec::Zero(3), Vec::Constant(3, -1.0), Vec::Constant(3, 1.0), sphereOptions());
  const auto& c = es.ask();
  ASSERT_EQ(c.size(), 32u);
  for (int k = 0; k < 16; ++k) EXPECT_LT((c[2 * k] + c[2 * k + 1]).norm(), 1e-12);
  EXPECT_GT((c[0] - c[2]).norm(), 1e-3);
}

TEST(EvolutionStrategy, WeightDecayPullsTowardsTheBoxCentreOnAFlatFitness) {
  EvolutionStrategy::Options o = sphereOptions();
  o.weight_decay = 1.0;
  o.learning_rate_decay = 1.0;
  EvolutionStrategy es(Vec::Constant(2, 4.0), Vec::Constant(2, 0.0), Vec::Constant(2, 5.0), o);
  es.optimize([](const Vec&, std::uint64_t, int) { return 1.0; }, 20);  // ties: zero gradient
  // Zero gradient: only the decay acts, z <- z (1 - lr wd) per generation; z0 = (4 - 2.5) / 2.5.
  EXPECT_NEAR(es.mean()(0), 2.5 + 2.5 * 0.6 * std::pow(1.0 - 0.05, 20), 1e-12);
  EvolutionStrategy none(Vec::Constant(2, 4.0), Vec::Constant(2, 0.0), Vec::Constant(2, 5.0), sphereOptions());
  none.optimize([](const Vec&, std::uint64_t, int) { return 1.0; }, 20);
  EXPECT_EQ(none.mean()(0), 4.0);
}

TEST(EvolutionStrategy, EvaluationIndicesAreConsecutiveAndCounted) {
  EvolutionStrategy::Options o = sphereOptions();
  o.population = 4;
  o.threads = 2;
  EvolutionStrategy es(Vec::Zero(2), Vec::Constant(2, -1.0), Vec::Constant(2, 1.0), o);
  std::vector<std::atomic<int>> seen(15);
  int calls = 0;
  es.optimize([&](const Vec&, std::uint64_t i, int) {
    seen.at(i)++;
    return 0.0;
  }, 3, [&](const EvolutionStrategy::GenerationStats& s) {
    ++calls;
    EXPECT_EQ(s.generation, calls);
    EXPECT_EQ(s.evaluations, 5u * calls);
  });
  EXPECT_EQ(calls, 3);
  for (int i = 0; i < 15; ++i) EXPECT_EQ(seen[i], 1) << i;
}

TEST(EvolutionStrategy, RefusesBadInputsNamingThem) {
  const Vec lo = Vec::Constant(2, -1.0), hi = Vec::Constant(2, 1.0);
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EvolutionStrategy::Options o = sphereOptions();
  o.sigma = -1.0;
  EXPECT_THAT(message([&] { EvolutionStrategy(Vec::Zero(2), lo, hi, o); }), HasSubstr("sigma"));
  o = sphereOptions();
  o.population = 7;
  EXPECT_THAT(message([&] { EvolutionStrategy(Vec::Zero(2), lo, hi, o); }), HasSubstr("population = 7"));
  EXPECT_THAT(message([&] { EvolutionStrategy(Vec::Constant(2, 3.0), lo, hi, sphereOptions()); }),
              HasSubstr("initial parameter 0 = 3"));
  EXPECT_THAT(message([&] { EvolutionStrategy(Vec::Zero(3), lo, hi, sphereOptions()); }), HasSubstr("sizes"));
  EvolutionStrategy es(Vec::Zero(2), lo, hi, sphereOptions());
  EXPECT_THAT(message([&] { es.tell(std::vector<double>(32, 0.0)); }), HasSubstr("without ask"));
  es.ask();
  EXPECT_THAT(message([&] { es.tell(std::vector<double>(3, 0.0)); }), HasSubstr("got 3"));
  std::vector<double> f(32, 0.0);
  f[5] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(message([&] { es.tell(f); }), HasSubstr("candidate 5"));
  EXPECT_THAT(message([&] { es.optimize([](const Vec&, std::uint64_t, int) {
                return std::numeric_limits<double>::infinity();
              }, 1); }),
              HasSubstr("not finite"));
}

}  // namespace
}  // namespace asc_fish

namespace asc_fish {
namespace {

TEST(EvolutionStrategy, PerturbationNoiseReproducesTheCandidates) {
  EvolutionStrategy::Options o;
  o.population = 4;
  o.sigma = 0.1;
  o.seed = 42;
  const Vec lo = Vec::Constant(3, -2.0), hi = Vec::Constant(3, 2.0);
  EvolutionStrategy es(Vec::Zero(3), lo, hi, o);
  const auto& c = es.ask();
  // z = 0 and half width 2: candidate 2k = 2 * sigma * eps_k.
  EXPECT_LT((c[2] - 2.0 * 0.1 * EvolutionStrategy::perturbationNoise(42, 0, 1, 3)).norm(), 1e-15);
}

}  // namespace
}  // namespace asc_fish

// CpgSearch: with no scan it is the paper's ES bit for bit; the scan is deterministic and finds a
// travelling wave the local ES cannot reach; it converges on a known optimum; bad input refused.
#include <gtest/gtest.h>

#include <cmath>

#include "asc_fish/core/cpg/cpg_params.h"
#include "asc_fish/core/cpg/cpg_search.h"
#include "asc_fish/core/cpg/random_gait.h"

using namespace asc_fish;

namespace {

EvolutionStrategy::Options esOptions() {
  EvolutionStrategy::Options o;
  o.population = 16;
  o.sigma = 0.03;
  o.learning_rate = 0.02;
  o.seed = 7;
  return o;
}

Eigen::VectorXd lo() { return CpgParams::lowerBounds(); }
Eigen::VectorXd hi() { return CpgParams::upperBounds(); }
Eigen::VectorXd normalised(const Eigen::VectorXd& x) {
  return (x - 0.5 * (lo() + hi())).cwiseQuotient(0.5 * (hi() - lo()));
}

// Runs `generations` generations of ask/tell, evaluating the batch in the given order (reversed
// stands for another thread interleaving: results go to slots by index either way).
template <typename F>
void drive(CpgSearch& s, const F& f, int generations, bool reversed = false) {
  for (int g = 0; g < generations; ++g) {
    const std::vector<Eigen::VectorXd> batch = s.ask();
    std::vector<double> fit(batch.size());
    for (std::size_t k = 0; k < batch.size(); ++k) {
      const std::size_t i = reversed ? batch.size() - 1 - k : k;
      fit[i] = f(batch[i]);
    }
    s.tell(fit);
  }
}

// A caricature of the fish's score: positive only for a head-to-tail wave (lags 0.5-1.2 rad) with
// synchronised frequencies near 1.2 Hz; a backward wave is punished in proportion to its amplitude,
// so from a backward start the local gradient says "stop swimming" (amplitude to zero).
double caricature(const Eigen::VectorXd& x) {
  const double amp = x.segment(0, 4).mean();
  const double f_spread = x.segment(4, 4).maxCoeff() - x.segment(4, 4).minCoeff();
  const double f = x.segment(4, 4).mean();
  const double lag = x.segment(9, 3).mean();
  const double thrust = amp * std::sin(lag) * std::exp(-f_spread * f_spread * 4.0) *
                        std::exp(-(f - 1.2) * (f - 1.2));
  return thrust - 0.2 * amp * amp - 0.1 * x.segment(12, 4).squaredNorm();
}

}  // namespace

TEST(CpgSearch, WithoutAScanItIsThePapersEsBitForBit) {
  const Eigen::VectorXd x0 = randomCpgParams(3).toVector();
  EvolutionStrategy es(x0, lo(), hi(), esOptions());
  CpgSearch search(x0, esOptions(), 0);
  for (int g = 0; g < 5; ++g) {
    const std::vector<Eigen::VectorXd> cand = es.ask();
    const std::vector<Eigen::VectorXd> batch = search.ask();
    ASSERT_EQ(batch.size(), cand.size() + 1);  // + the mean
    std::vector<double> f;
    for (std::size_t i = 0; i < cand.size(); ++i) {
      EXPECT_EQ(batch[i], cand[i]);
      f.push_back(caricature(cand[i]));
    }
    EXPECT_EQ(batch.back(), es.mean());
    es.tell(f);
    f.push_back(caricature(batch.back()));
    search.tell(f);
    EXPECT_EQ(search.mean(), es.mean());
  }
}

TEST(CpgSearch, TheScanIsTheSameWhateverOrderTheBatchIsEvaluatedIn) {
  const Eigen::VectorXd x0 = randomCpgParams(1).toVector();
  CpgSearch a(x0, esOptions(), CpgSearch::kScanStages), b(x0, esOptions(), CpgSearch::kScanStages);
  drive(a, caricature, 8, false);
  drive(b, caricature, 8, true);
  EXPECT_EQ(a.best(), b.best());
  EXPECT_EQ(a.mean(), b.mean());
  EXPECT_EQ(a.bestFitness(), b.bestFitness());
}

TEST(CpgSearch, ScanPointsStayInTheBoxAndFillTheBatch) {
  for (std::uint64_t seed : {1, 2, 3, 101, 102}) {
    const Eigen::VectorXd x0 = randomCpgParams(seed).toVector();
    for (int stage = 0; stage < CpgSearch::kScanStages; ++stage) {
      for (int count : {5, 17, 33}) {
        const auto pts = CpgSearch::scanPoints(stage, x0, x0, count);
        ASSERT_EQ(static_cast<int>(pts.size()), count);
        for (const auto& p : pts) EXPECT_NO_THROW(CpgParams::fromVector(p)) << "stage " << stage;
      }
    }
    // Stage 1 starts with the initial point and then sets one frequency and one lag per point.
    const auto first = CpgSearch::scanPoints(0, x0, x0, 17);
    EXPECT_EQ(first[0], x0);
    for (std::size_t i = 1; i < first.size(); ++i) {
      EXPECT_DOUBLE_EQ(first[i].segment(4, 4).maxCoeff(), first[i].segment(4, 4).minCoeff());
      EXPECT_DOUBLE_EQ(first[i](9), first[i](11));
    }
  }
}

TEST(CpgSearch, TheScanEscapesWhereTheLocalEsStopsSwimming) {
  // Random gait 1 (tail amplitude 0.013 rad, frequencies 0.4-2.8 Hz, lags of both signs).
  const Eigen::VectorXd x0 = randomCpgParams(1).toVector();
  CpgSearch es_alone(x0, esOptions(), 0), scan(x0, esOptions(), CpgSearch::kScanStages);
  drive(es_alone, caricature, 30);
  drive(scan, caricature, 30);
  EXPECT_LT(es_alone.bestFitness(), 0.02);  // the paper's ES from this start: no swimming
  EXPECT_GT(scan.bestFitness(), 0.1);
  const Eigen::VectorXd& b = scan.best();
  EXPECT_GT(b.segment(9, 3).mean(), 0.3);  // a head-to-tail wave
  EXPECT_LT(b.segment(4, 4).maxCoeff() - b.segment(4, 4).minCoeff(), 0.2);
  EXPECT_GE(scan.bestFitness(), es_alone.bestFitness());
}

TEST(CpgSearch, ConvergesOnAShiftedSphereInTheBox) {
  // Optimum inside the box away from the centre, in normalised units; after the scan the ES must
  // bring both the mean and the best within 0.03 of it on every coordinate.
  Eigen::VectorXd target(16);
  for (int i = 0; i < 16; ++i) target(i) = 0.6 * std::sin(1.7 * i + 0.3);
  auto sphere = [&](const Eigen::VectorXd& x) { return -(normalised(x) - target).squaredNorm(); };
  EvolutionStrategy::Options o = esOptions();
  o.sigma = 0.05;
  o.learning_rate = 0.03;
  o.learning_rate_decay = 0.99;  // Adam at a constant rate hovers about lr around the optimum
  CpgSearch s(randomCpgParams(5).toVector(), o, CpgSearch::kScanStages);
  drive(s, sphere, 300);
  const Eigen::VectorXd zm = normalised(s.mean()), zb = normalised(s.best());
  for (int i = 0; i < 16; ++i) {
    EXPECT_NEAR(zm(i), target(i), 0.03) << "mean, coordinate " << i;
    EXPECT_NEAR(zb(i), target(i), 0.03) << "best, coordinate " << i;
  }
}

TEST(CpgSearch, BadInputIsRefusedNamingIt) {
  Eigen::VectorXd x0 = randomCpgParams(1).toVector();
  EXPECT_THROW(CpgSearch(x0, esOptions(), 4), std::invalid_argument);
  EXPECT_THROW(CpgSearch(x0, esOptions(), -1), std::invalid_argument);
  x0(1) = 0.7;  // amplitude[1] outside [0, 0.6]
  try {
    CpgSearch s(x0, esOptions(), 3);
    FAIL() << "an initial point outside the box was accepted";
  } catch (const CpgParamError& e) {
    EXPECT_NE(std::string(e.what()).find("amplitude[1]"), std::string::npos) << e.what();
  }
  CpgSearch s(randomCpgParams(1).toVector(), esOptions(), 3);
  EXPECT_THROW(s.tell({1.0}), std::invalid_argument);  // tell before ask
  const auto batch = s.ask();
  EXPECT_THROW(s.tell(std::vector<double>(batch.size() - 1, 0.0)), std::invalid_argument);
  std::vector<double> f(batch.size(), 0.0);
  f[3] = NAN;
  EXPECT_THROW(s.tell(f), std::invalid_argument);
}

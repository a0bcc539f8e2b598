#include "asc_fish/core/learning/sac.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "asc_fish/core/learning/small_gemm.h"

#include "support/learner_fixture.h"

namespace asc_fish {
namespace {

CompensatorConfig smallConfig() { return smallLearnerConfig("sac"); }

SacD::Batch randomBatch(int obs_dim, int act_dim, int n, Rng& rng) { return randomLearnerBatch(obs_dim, act_dim, n, rng, 3); }

// rows x cols standard normals drawn from rng: observations, or the policy's reparameterisation noise.
Eigen::MatrixXd normals(int rows, int cols, Rng& rng) {
  Eigen::MatrixXd m(rows, cols);
  rng.fillNormal(m);
  return m;
}

// n exploring steps on random 3-entry observations (reward: the second entry), each with an update:
// what the mirror and prior tests learn on before they check the actor again.
void learnOnRandomTransitions(Sac& sac, Rng& rng, int n) {
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd o(3), next(3);
    for (int k = 0; k < 3; ++k) {
      o[k] = rng.normal();
      next[k] = rng.normal();
    }
    sac.observe(o, sac.act(o, false), o[1], next, false);
    sac.update();
  }
}

// The finite-difference checks of the SAC losses: a small SAC at alpha 0.3, a batch of 7
// transitions and its reparameterisation noise, drawn from rng (seeded by the test).
class SacLossGradient : public ::testing::Test {
 protected:
  void draw(std::uint64_t seed) {
    sac.setLogAlpha(std::log(0.3));
    rng = Rng(seed);
    batch = randomBatch(3, 2, 7, rng);
    eps = normals(2, 7, rng);
  }
  SacD sac{smallConfig()};
  Rng rng{0};
  SacD::Batch batch;
  Eigen::MatrixXd eps;
};

TEST_F(SacLossGradient, CriticLossGradientMatchesFiniteDifferences) {
  draw(7);
  // Targets different from the critics, so the bootstrap term is not a copy of Q.
  rng.fillNormal(sac.q1Target().params());
  sac.q2Target().params() *= 0.5;
  Eigen::VectorXd g1, g2;
  sac.criticLoss(batch, eps, &g1, &g2);
  EXPECT_GT(g1.norm(), 1e-3);
  const auto loss = [&] { return sac.criticLoss(batch, eps, nullptr, nullptr); };
  expectGradientMatches(sac.q1Net().params(), g1, loss, "Q1");
  expectGradientMatches(sac.q2Net().params(), g2, loss, "Q2");
}

TEST_F(SacLossGradient, ActorLossGradientThroughQAndLogProbMatchesFiniteDifferences) {
  draw(8);
  // Critics that care about the action, so the gradient through Q is not negligible.
  sac.q1Net().params() *= 3.0;
  sac.q2Net().params() *= 2.0;
  Eigen::VectorXd g;
  SacD::RowVector log_prob;
  sac.actorLoss(batch.obs, eps, &g, &log_prob);
  const Eigen::MatrixXd raw = [&] {
    Mlp<double>::Cache c;
    return Eigen::MatrixXd(sac.actorNet().forward(batch.obs, c));
  }();
  ASSERT_GT(raw.bottomRows(2).minCoeff(), SacD::kLogStdMin);  // inside the clamp: no kink
  ASSERT_LT(raw.bottomRows(2).maxCoeff(), SacD::kLogStdMax);
  EXPECT_GT(g.norm(), 1e-3);
  expectGradientMatches(sac.actorNet().params(), g,
                        [&] { return sac.actorLoss(batch.obs, eps, nullptr, nullptr); }, "actor");

  // Both parts matter: with alpha ~ 0 only the Q part is left, and the gradient changes.
  sac.setLogAlpha(-30.0);
  Eigen::VectorXd g_q_only;
  sac.actorLoss(batch.obs, eps, &g_q_only, nullptr);
  EXPECT_GT((g - g_q_only).norm(), 1e-3);
}

// The mirrored actor's gradient runs through its odd mean and even log sigma to both halves of the
// network's batch [o, M o]: checked the same way, with a mirror that flips one entry.
TEST(Sac, ActorLossGradientOfAMirroredActorMatchesFiniteDifferences) {
  CompensatorConfig c = smallConfig();
  c.mirror = {1.0, -1.0, 1.0};
  SacD sac(c);
  sac.setLogAlpha(std::log(0.3));
  Rng rng(9);
  const SacD::Batch batch = randomBatch(3, 2, 7, rng);
  const Eigen::MatrixXd eps = normals(2, 7, rng);
  sac.q1Net().params() *= 3.0;
  sac.q2Net().params() *= 2.0;
  Eigen::VectorXd g;
  sac.actorLoss(batch.obs, eps, &g, nullptr);
  EXPECT_GT(g.norm(), 1e-3);
  expectGradientMatches(sac.actorNet().params(), g,
                        [&] { return sac.actorLoss(batch.obs, eps, nullptr, nullptr); }, "mirrored actor");
}

// With a prior the mean is net(o) + prior . o, a shift with no parameters: the gradient is the
// network's, checked against finite differences alone and with a mirror (prior odd under it).
TEST(Sac, ActorLossGradientWithAPriorMatchesFiniteDifferences) {
  for (const bool with_mirror : {false, true}) {
    CompensatorConfig c = smallConfig();
    c.prior = with_mirror ? std::vector<double>{0.0, -2.0, 0.0} : std::vector<double>{0.5, 0.0, -2.0};
    if (with_mirror) c.mirror = {1.0, -1.0, 1.0};
    SacD sac(c);
    sac.setLogAlpha(std::log(0.3));
    Rng rng(10);
    const SacD::Batch batch = randomBatch(3, 2, 7, rng);
    const Eigen::MatrixXd eps = normals(2, 7, rng);
    sac.q1Net().params() *= 3.0;
    sac.q2Net().params() *= 2.0;
    Eigen::VectorXd g, g_plain;
    sac.actorLoss(batch.obs, eps, &g, nullptr);
    EXPECT_GT(g.norm(), 1e-3);
    expectGradientMatches(sac.actorNet().params(), g,
                          [&] { return sac.actorLoss(batch.obs, eps, nullptr, nullptr); },
                          with_mirror ? "actor with a mirror and a prior" : "actor with a prior");
    // The pull towards the prior adds its own gradient, checked the same way.
    CompensatorConfig pulled = c;
    pulled.prior_weight = 0.7;
    SacD pull(pulled);
    pull.setLogAlpha(std::log(0.3));
    pull.q1Net().params() = sac.q1Net().params();
    pull.q2Net().params() = sac.q2Net().params();
    Eigen::VectorXd g_pull;
    const double l_pull = pull.actorLoss(batch.obs, eps, &g_pull, nullptr);
    EXPECT_GT(l_pull, sac.actorLoss(batch.obs, eps, nullptr, nullptr));
    EXPECT_GT((g_pull - g).norm(), 1e-6);
    expectGradientMatches(pull.actorNet().params(), g_pull,
                          [&] { return pull.actorLoss(batch.obs, eps, nullptr, nullptr); },
                          with_mirror ? "actor pulled to its prior, with a mirror" : "actor pulled to its prior");
    // The prior moves the samples, so the loss's gradient is not the plain actor's.
    c.prior.clear();
    SacD plain(c);
    plain.setLogAlpha(std::log(0.3));
    plain.q1Net().params() = sac.q1Net().params();
    plain.q2Net().params() = sac.q2Net().params();
    plain.actorLoss(batch.obs, eps, &g_plain, nullptr);
    EXPECT_GT((g - g_plain).norm(), 1e-6);
  }
}

TEST(Sac, TemperatureLossGradientMatchesFiniteDifferences) {
  SacD sac(smallConfig());
  SacD::RowVector log_prob(5);
  log_prob << -1.0, 0.5, -3.0, 2.0, -0.2;
  sac.setLogAlpha(0.4);
  double g = 0.0;
  sac.alphaLoss(log_prob, &g);
  const double h = 1e-6;
  sac.setLogAlpha(0.4 + h);
  const double up = sac.alphaLoss(log_prob, nullptr);
  sac.setLogAlpha(0.4 - h);
  const double down = sac.alphaLoss(log_prob, nullptr);
  EXPECT_NEAR(g, (up - down) / (2 * h), 1e-8);
  EXPECT_NEAR(g, -(log_prob.mean() + sac.targetEntropy()), 1e-12);
  EXPECT_EQ(sac.targetEntropy(), -2.0);  // -act_dim by default
}

TEST(Sac, LogProbabilityIsTheSquashedGaussianAndStableWhenSaturated) {
  SacD sac(smallConfig());
  Rng rng(9);
  const Eigen::MatrixXd obs = normals(3, 4, rng), eps = normals(2, 4, rng);
  Eigen::MatrixXd y;
  SacD::RowVector lp;
  sac.samplePolicy(obs, eps, &y, &lp);
  Mlp<double>::Cache c;
  const Eigen::MatrixXd out = sac.actorNet().forward(obs, c);
  for (int j = 0; j < 4; ++j) {
    double naive = 0.0;
    for (int i = 0; i < 2; ++i) {
      const double sigma = std::exp(out(2 + i, j));
      const double u = out(i, j) + sigma * eps(i, j);
      EXPECT_NEAR(y(i, j), std::tanh(u), 1e-12);
      naive += -0.5 * eps(i, j) * eps(i, j) - std::log(sigma) - 0.5 * std::log(2 * M_PI) -
               std::log(1 - std::tanh(u) * std::tanh(u));
    }
    EXPECT_NEAR(lp[j], naive, 1e-9);
  }
  // Push the mean far into saturation, where 1 - tanh^2 rounds to 0 and the naive form is inf.
  const int mu_bias = static_cast<int>(sac.actorNet().numParams()) - 4;  // last layer's b[0]
  sac.actorNet().params()[mu_bias] = 40.0;
  sac.samplePolicy(obs, eps, &y, &lp);
  EXPECT_TRUE(lp.allFinite());
  EXPECT_GT(lp.minCoeff(), 40.0);  // log(1 - tanh^2 u) ~ log 4 - 2|u| -> a large finite density
}

TEST(Sac, TemperatureFallsInsteadOfDivergingWithASmallActionScale) {
  // The trap (see sac.h): measured in the K_l = 0.02 space the entropy cannot reach -act_dim and
  // alpha would grow without bound. With the tanh-space log-probability it must fall here, where
  // the initial policy (sigma ~ 1) is far more random than the target.
  CompensatorConfig c = smallConfig();
  c.obs_dim = 5;
  c.act_dim = 4;
  c.hidden_sizes = {32, 32};
  c.batch_size = 64;
  c.lr = 3e-3;
  Sac sac(c);
  Rng rng(1);
  for (int i = 0; i < 500; ++i) {
    Eigen::VectorXd o(5), o2(5);
    for (int k = 0; k < 5; ++k) {
      o[k] = rng.normal();
      o2[k] = rng.normal();
    }
    sac.observe(o, sac.act(o, false), 0.0, o2, false);
  }
  UpdateStats s;
  for (int i = 0; i < 1000; ++i) s = sac.update();
  ASSERT_TRUE(s.updated);
  EXPECT_LT(s.alpha, 0.5);
  EXPECT_TRUE(std::isfinite(s.critic_loss));
}

TEST(Sac, ActionsAreBoundedByTheScaleAndTheMeanIsRepeatable) {
  CompensatorConfig c = smallConfig();
  c.action_scale = 0.02;
  Sac sac(c);
  Rng rng(3);
  for (int i = 0; i < 500; ++i) {
    Eigen::VectorXd o(3);
    for (int k = 0; k < 3; ++k) o[k] = 50.0 * rng.normal();  // far outside the normal range
    const Eigen::VectorXd a = sac.act(o, false);
    ASSERT_EQ(a.size(), 2);
    EXPECT_LE(a.cwiseAbs().maxCoeff(), 0.02);
    EXPECT_LE(sac.act(o, true).cwiseAbs().maxCoeff(), 0.02);
  }
  const Eigen::Vector3d o(0.1, -0.2, 0.3);
  EXPECT_EQ(sac.act(o, true), sac.act(o, true));
  EXPECT_NE(sac.act(o, false), sac.act(o, false));
}

// Exploration that does not dither the servos: with initial_log_std the first actions spread by
// about K_l * sigma around the mean for every observation, and nothing else of the learner changes.
TEST(Sac, InitialLogStdSetsTheFirstSpreadAndNothingElse) {
  CompensatorConfig c = smallConfig();
  c.action_scale = 0.1;
  Sac wide(c);
  c.initial_log_std = -3.0;
  Sac narrow(c);
  const double sigma = std::exp(-3.0);
  Rng rng(4);
  for (int trial = 0; trial < 3; ++trial) {
    Eigen::VectorXd o(3);
    for (int k = 0; k < 3; ++k) o[k] = 2.0 * rng.normal();
    const Eigen::VectorXd mean = narrow.act(o, true);
    EXPECT_EQ(mean, wide.act(o, true)) << "the mean moved";
    Eigen::ArrayXd sum_sq = Eigen::ArrayXd::Zero(2);
    Eigen::ArrayXd wide_sq = Eigen::ArrayXd::Zero(2);
    const int n = 4000;
    for (int i = 0; i < n; ++i) {
      sum_sq += (narrow.act(o, false) - mean).array().square();
      wide_sq += (wide.act(o, false) - wide.act(o, true)).array().square();
    }
    const Eigen::ArrayXd spread = (sum_sq / n).sqrt();
    // tanh'(mu) * K_l * sigma, tanh' in (0.5, 1] for the untrained means here.
    for (int j = 0; j < 2; ++j) {
      EXPECT_LT(spread[j], 1.05 * 0.1 * sigma);
      EXPECT_GT(spread[j], 0.5 * 0.1 * sigma);
      EXPECT_GT(std::sqrt(wide_sq[j] / n), 4.0 * spread[j]) << "without it the spread is the whole box";
    }
  }
  // The critics are drawn as without it: the same random stream after the actor.
  EXPECT_EQ(narrow.q1Net().params(), wide.q1Net().params());
}

// Odd under the mirror: the mirrored observation's action is the action negated, for the mean and
// for a sample with the noise negated, with the same log-probability; on the mirror's fixed points
// (the entry it flips at 0) the mean is 0. Learning keeps it so. Without a mirror it is not odd.
TEST(Sac, AMirroredActorIsOddAndStaysOddWhileLearning) {
  CompensatorConfig c = smallConfig();
  c.mirror = {1.0, -1.0, 1.0};
  c.initial_log_std = -1.0;  // not the clamp's edge, so the spread is the network's
  Sac sac(c);
  Rng rng(11);
  const auto expectOdd = [&](const char* when) {
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::Matrix<float, 3, 1> o;
      for (int k = 0; k < 3; ++k) o[k] = static_cast<float>(2.0 * rng.normal());
      const Eigen::Matrix<float, 3, 1> m(o[0], -o[1], o[2]);
      Eigen::MatrixXf eps(2, 1);
      rng.fillNormal(eps);
      Eigen::MatrixXf y, ym;
      Sac::RowVector lp, lpm;
      sac.samplePolicy(o, eps, &y, &lp);
      sac.samplePolicy(m, -eps, &ym, &lpm);
      EXPECT_LT((y + ym).cwiseAbs().maxCoeff(), 1e-6) << when;
      EXPECT_NEAR(lp[0], lpm[0], 1e-4) << when;
      const Eigen::Vector3d on_course(o[0], 0.0, o[2]);
      EXPECT_LT(sac.act(on_course, true).cwiseAbs().maxCoeff(), 1e-8) << when;
      EXPECT_GT(sac.act(o.cast<double>(), true).cwiseAbs().maxCoeff(), 1e-6) << when << ": the mean is not all zero";
    }
  };
  expectOdd("untrained");
  learnOnRandomTransitions(sac, rng, 60);
  ASSERT_GT(sac.updates(), 0);
  expectOdd("after learning");

  Sac plain(smallConfig());
  const Eigen::Vector3d o(0.3, 0.7, -0.4), m(0.3, -0.7, -0.4);
  EXPECT_GT((plain.act(o, true) + plain.act(m, true)).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(Sac, RefusesABadMirrorNamingIt) {
  for (const std::vector<double>& bad : {std::vector<double>{1.0, -1.0}, std::vector<double>{1.0, 0.5, -1.0}}) {
    CompensatorConfig c = smallConfig();
    c.mirror = bad;
    try {
      Sac s(c);
      FAIL() << "a mirror of " << bad.size() << " signs was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), testing::HasSubstr("mirror"));
    }
  }
  CompensatorConfig c = smallLearnerConfig("ddpg");
  c.mirror = {1.0, -1.0, 1.0};
  try {
    makeCompensator(c);
    FAIL() << "a mirror was accepted for ddpg";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("mirror"));
    EXPECT_THAT(e.what(), testing::HasSubstr("unset unless algorithm is sac"));
  }
}

// The prior is a fixed shift of the mean before the squash: the action is K_l tanh(net(o) + prior . o)
// with the same network as without it (the random stream is not touched), untrained and after
// learning (the prior itself never moves); so a course prior is the hand course law where the
// network is 0.
TEST(Sac, APriorShiftsTheMeanBeforeTheSquashAndIsNotLearnt) {
  CompensatorConfig c = smallConfig();
  c.prior = {0.0, 0.0, -5.0};
  c.initial_log_std = -1.0;
  Sac sac(c);
  CompensatorConfig p = c;
  p.prior.clear();
  Sac plain(p);
  EXPECT_EQ(sac.actorNet().params(), plain.actorNet().params());
  EXPECT_EQ(sac.q1Net().params(), plain.q1Net().params());
  Rng rng(12);
  const auto expectShifted = [&](const char* when) {
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::VectorXd o(3);
      for (int k = 0; k < 3; ++k) o[k] = rng.normal();
      Mlp<float>::Cache cache;
      const Eigen::MatrixXf out = sac.actorNet().forward(o.cast<float>(), cache);
      const Eigen::VectorXd mean = out.col(0).head(2).cast<double>();
      const Eigen::VectorXd expected = 0.02 * (mean.array() - 5.0 * o[2]).tanh().matrix();
      EXPECT_LT((sac.act(o, true) - expected).cwiseAbs().maxCoeff(), 1e-6) << when;
    }
  };
  expectShifted("untrained");
  // The shift shows in the action: on the same input it is not the plain actor's, in every joint.
  const Eigen::VectorXd o(Eigen::Vector3d(0.4, -0.2, 0.1));
  EXPECT_GT((sac.act(o, true) - plain.act(o, true)).cwiseAbs().minCoeff(), 1e-4);
  learnOnRandomTransitions(sac, rng, 60);
  ASSERT_GT(sac.updates(), 0);
  EXPECT_NE(sac.actorNet().params(), plain.actorNet().params());
  expectShifted("after learning");
}

TEST(Sac, RefusesABadPriorNamingIt) {
  const auto refused = [](CompensatorConfig c, const char* needle) {
    try {
      makeCompensator(c);
      FAIL() << "accepted: " << needle;
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), testing::HasSubstr("prior"));  // prior or prior_weight
      EXPECT_THAT(e.what(), testing::HasSubstr(needle));
    }
  };
  CompensatorConfig c = smallConfig();
  c.prior = {1.0, 2.0};
  refused(c, "one weight per observation entry");
  c.prior = {0.0, std::nan(""), 0.0};
  refused(c, "finite");
  c.prior = {0.0, 1.0, 0.0};
  c.mirror = {1.0, 1.0, -1.0};
  refused(c, "0 on every entry the mirror keeps (entry 1)");
  c.prior = {0.0, 0.0, 1.0};
  c.mirror.clear();
  c.prior_weight = -1.0;
  refused(c, "finite and >= 0");
  c.prior.clear();
  c.prior_weight = 1.0;
  refused(c, "0 unless a prior is set");
  c.prior_weight = 0.0;
  c.prior = {0.0, 1.0, 0.0};
  c.mirror = {1.0, -1.0, 1.0};
  EXPECT_NO_THROW(makeCompensator(c));
  CompensatorConfig d = smallLearnerConfig("ddpg");
  d.prior = {0.0, 1.0, 0.0};
  refused(d, "unset unless algorithm is sac");
}

TEST(Sac, RefusesAnInitialLogStdOutsideItsClampOrForDdpg) {
  for (double bad : {-6.0, 2.5, std::nan("")}) {
    CompensatorConfig c = smallConfig();
    c.initial_log_std = bad;
    try {
      Sac s(c);
      FAIL() << "initial_log_std = " << bad << " was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), testing::HasSubstr("initial_log_std"));
    }
  }
  CompensatorConfig c = smallLearnerConfig("ddpg");
  c.initial_log_std = -2.0;
  try {
    makeCompensator(c);
    FAIL() << "initial_log_std was accepted for ddpg";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("unset unless algorithm is sac"));
  }
}

TEST(Sac, RefusesBadInputsAndConfigs) {
  Sac sac(smallConfig());
  EXPECT_THROW(sac.act(Eigen::VectorXd::Zero(2), true), std::invalid_argument);
  EXPECT_THROW(sac.act(Eigen::Vector3d(0, NAN, 0), true), std::invalid_argument);
  // A dynamic vector: gcc 12's -Warray-bounds misreads a fixed Vector2d temporary here.
  const Eigen::VectorXd outside = Eigen::VectorXd::Constant(2, 0.03);
  EXPECT_THROW(sac.observe(Eigen::VectorXd::Zero(3), outside, 0.0, Eigen::VectorXd::Zero(3), false),
               std::invalid_argument);
  EXPECT_EQ(sac.bufferSize(), 0);
  CompensatorConfig c = smallConfig();
  c.action_scale = -1.0;
  try {
    Sac bad(c);
    FAIL() << "a negative action scale was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("action_scale = -1"));
  }
  c = smallConfig();
  c.algorithm = "ppo";
  try {
    makeCompensator(c);
    FAIL() << "an unknown algorithm was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("algorithm = 'ppo'"));
  }
  c.algorithm = "ddpg";
  EXPECT_THROW(Sac{c}, std::invalid_argument);
  EXPECT_EQ(makeCompensator(c)->algorithm(), "ddpg");
  c.algorithm = "sac";
  EXPECT_EQ(makeCompensator(c)->algorithm(), "sac");
}

TEST(Sac, SameSeedSameRunOtherSeedOtherRun) {
  const auto run = [](std::uint64_t seed) {
    CompensatorConfig c = smallConfig();
    c.seed = seed;
    Sac sac(c);
    Rng data(42);
    Eigen::VectorXd o(3), o2(3);
    for (int i = 0; i < 100; ++i) {
      for (int k = 0; k < 3; ++k) {
        o[k] = data.normal();
        o2[k] = data.normal();
      }
      sac.observe(o, sac.act(o, false), data.normal(), o2, false);
      sac.update();
    }
    return sac.act(Eigen::Vector3d(0.3, 0.2, 0.1), true);
  };
  EXPECT_EQ(run(5), run(5));
  EXPECT_NE(run(5), run(6));
}

// The layer products' AVX-512 kernel (picked at run time where the CPU has it) must not change a
// seeded training: the same seed trains to the same bits with either kernel, at the fish's sizes
// (18 observations, 4 actions, 2 x 32 tanh, as every seeded table in the docs) and at RLtools'
// Pendulum sizes (2 x 64 ReLU, batch 100).
TEST(Sac, SameSeedSameBitsWithEitherLayerProductKernel) {
  if (!gemmKernelAvailable(GemmKernel::kAvx512)) {
    GTEST_SKIP() << "no AVX-512 kernel here (another build than the default AVX2 + FMA one, or a CPU "
                    "without AVX-512F): only the portable kernel runs";
  }
  const GemmKernel before = gemmKernel();
  struct Shape {
    int obs, act, hidden, batch;
    const char* activation;
  };
  for (const Shape& shape : {Shape{18, 4, 32, 256, "tanh"}, Shape{3, 1, 64, 100, "relu"}}) {
    const auto train = [&](GemmKernel kernel) {
      setGemmKernel(kernel);
      CompensatorConfig c = smallConfig();
      c.obs_dim = shape.obs;
      c.act_dim = shape.act;
      c.hidden_sizes = {shape.hidden, shape.hidden};
      c.activation = shape.activation;
      c.batch_size = shape.batch;
      c.update_after = shape.batch;
      c.lr = 1e-3;
      Sac sac(c);
      Rng data(42);
      Eigen::VectorXd o(shape.obs), o2(shape.obs);
      for (int i = 0; i < shape.batch + 150; ++i) {
        for (int k = 0; k < shape.obs; ++k) {
          o[k] = data.normal();
          o2[k] = data.normal();
        }
        sac.observe(o, sac.act(o, false), data.normal(), o2, i % 50 == 49);
        sac.update();
      }
      Eigen::VectorXf all(sac.actorNet().numParams() + sac.q1Net().numParams() + sac.q2Net().numParams() + 1);
      all << sac.actorNet().params(), sac.q1Net().params(), sac.q2Net().params(), static_cast<float>(sac.alpha());
      return all;
    };
    const Eigen::VectorXf portable = train(GemmKernel::kPortable);
    const Eigen::VectorXf wide = train(GemmKernel::kAvx512);
    ASSERT_EQ(portable.size(), wide.size());
    EXPECT_EQ(std::memcmp(portable.data(), wide.data(), sizeof(float) * portable.size()), 0)
        << shape.activation << " " << shape.hidden << ": the kernels trained different parameters";
    // It trained: 150 updates moved the parameters away from their seeded start.
    setGemmKernel(GemmKernel::kPortable);
    CompensatorConfig fresh = smallConfig();
    fresh.obs_dim = shape.obs;
    fresh.act_dim = shape.act;
    fresh.hidden_sizes = {shape.hidden, shape.hidden};
    fresh.activation = shape.activation;
    Sac untrained(fresh);
    EXPECT_GT((untrained.actorNet().params() - wide.head(untrained.actorNet().numParams())).norm(), 1e-3);
  }
  setGemmKernel(before);
}

TEST(Sac, SolvesPendulumSwingUp) {
  CompensatorConfig c = pendulumLearnerConfig("sac");
  // lr 1e-3 rather than the default 3e-4: measured over seeds 1-3 at this budget, -122..-124
  // against -238..-403 (3e-4 needs about 16000 steps).
  c.lr = 1e-3;
  Sac sac(c);
  expectSolvesPendulumSwingUp(sac, "SAC");
}

}  // namespace
}  // namespace asc_fish

#include "asc_fish/core/learning/ddpg.h"

#include <gtest/gtest.h>

#include <cmath>

#include "support/learner_fixture.h"

namespace asc_fish {
namespace {

CompensatorConfig smallConfig() { return smallLearnerConfig("ddpg"); }

DdpgD::Batch randomBatch(int n, Rng& rng) { return randomLearnerBatch(3, 2, n, rng, 2); }

TEST(Ddpg, CriticAndActorGradientsMatchFiniteDifferences) {
  DdpgD ddpg(smallConfig());
  Rng rng(5);
  const auto batch = randomBatch(7, rng);
  rng.fillNormal(ddpg.qTarget().params());
  ddpg.qNet().params() *= 3.0;
  Eigen::VectorXd gq, ga;
  ddpg.criticLoss(batch, &gq);
  ddpg.actorLoss(batch.obs, &ga);
  EXPECT_GT(gq.norm(), 1e-3);
  EXPECT_GT(ga.norm(), 1e-3);
  expectGradientMatches(ddpg.qNet().params(), gq, [&] { return ddpg.criticLoss(batch, nullptr); },
                        "critic");
  expectGradientMatches(ddpg.actorNet().params(), ga,
                        [&] { return ddpg.actorLoss(batch.obs, nullptr); }, "actor");
}

TEST(Ddpg, ActionsAreBoundedAndExplorationIsNoisy) {
  Ddpg ddpg(smallConfig());
  Rng rng(3);
  for (int i = 0; i < 500; ++i) {
    Eigen::VectorXd o(3);
    for (int k = 0; k < 3; ++k) o[k] = 50.0 * rng.normal();
    EXPECT_LE(ddpg.act(o, false).cwiseAbs().maxCoeff(), 0.02);
    EXPECT_LE(ddpg.act(o, true).cwiseAbs().maxCoeff(), 0.02);
  }
  const Eigen::Vector3d o(0.1, -0.2, 0.3);
  EXPECT_EQ(ddpg.act(o, true), ddpg.act(o, true));
  EXPECT_NE(ddpg.act(o, false), ddpg.act(o, false));
  EXPECT_THROW(ddpg.act(Eigen::Vector3d(INFINITY, 0, 0), true), std::invalid_argument);
  CompensatorConfig c = smallConfig();
  c.algorithm = "sac";
  EXPECT_THROW(Ddpg{c}, std::invalid_argument);
  c.algorithm = "ddpg";
  c.exploration_noise = -0.1;
  EXPECT_THROW(Ddpg{c}, std::invalid_argument);
}

TEST(Ddpg, SolvesPendulumSwingUp) {
  CompensatorConfig c = pendulumLearnerConfig("ddpg");
  // DDPG needs the larger step and more exploration here (tried: lr 3e-4, noise 0.1 failed seeds).
  c.lr = 1e-3;
  c.exploration_noise = 0.2;
  Ddpg ddpg(c);
  expectSolvesPendulumSwingUp(ddpg, "DDPG");
}

}  // namespace
}  // namespace asc_fish

#pragma once
// The learner tests' fixture (sac_test, ddpg_test): a small config, a random replay batch, the
// finite-difference check of a loss gradient and the pendulum swing-up every learner must solve.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "asc_fish/core/learning/compensator.h"
#include "asc_fish/core/learning/replay_buffer.h"
#include "asc_fish/core/util/random.h"
#include "support/pendulum.h"

namespace asc_fish {

// Header only: the support library is linked into benchmarks too, which have no gtest.

// 3 observations, 2 actions, hidden {6, 5}, K_l 0.02, batches of 7, updates from the first step.
inline CompensatorConfig smallLearnerConfig(const std::string& algorithm) {
  CompensatorConfig c;
  c.algorithm = algorithm;
  c.obs_dim = 3;
  c.act_dim = 2;
  c.hidden_sizes = {6, 5};
  c.action_scale = 0.02;
  c.batch_size = 7;
  c.update_after = 0;
  c.seed = 4;
  return c;
}

// n transitions of normal observations and rewards, actions uniform in [-1, 1], every
// done_every-th one terminal.
inline ReplayBuffer<double>::Batch randomLearnerBatch(int obs_dim, int act_dim, int n, Rng& rng, int done_every) {
  ReplayBuffer<double>::Batch b;
  b.obs.resize(obs_dim, n);
  b.next_obs.resize(obs_dim, n);
  b.action.resize(act_dim, n);
  b.reward.resize(n);
  b.done.resize(n);
  rng.fillNormal(b.obs);
  rng.fillNormal(b.next_obs);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < act_dim; ++i) b.action(i, j) = rng.uniform(-1, 1);
    b.reward[j] = rng.normal();
    b.done[j] = j % done_every == 0 ? 1.0 : 0.0;
  }
  return b;
}


// grad, d loss / d params, against central differences (step 1e-6, relative tolerance 1e-6).
template <typename F>
void expectGradientMatches(Eigen::VectorXd& params, const Eigen::VectorXd& grad, F loss, const char* what) {
  ASSERT_EQ(params.size(), grad.size());
  const double h = 1e-6;
  for (Eigen::Index i = 0; i < params.size(); ++i) {
    const double keep = params[i];
    params[i] = keep + h;
    const double up = loss();
    params[i] = keep - h;
    const double down = loss();
    params[i] = keep;
    const double fd = (up - down) / (2 * h);
    EXPECT_NEAR(grad[i], fd, 1e-6 * std::max(1.0, std::abs(fd))) << what << " parameter " << i;
  }
}

// The pendulum for `algorithm`: its observation, one torque scaled to kMaxTorque (the scale is a
// parameter: 2 N m here, K_l on the fish), 1000 random steps before the first update, seed 1.
inline CompensatorConfig pendulumLearnerConfig(const std::string& algorithm) {
  CompensatorConfig c;
  c.algorithm = algorithm;
  c.obs_dim = Pendulum::kObsDim;
  c.act_dim = 1;
  c.action_scale = Pendulum::kMaxTorque;
  c.update_after = 1000;
  c.random_steps = 1000;
  c.seed = 1;
  return c;
}

// Random torques score about -1200 per episode; a swing-up that holds the top scores > -400: the
// mean deployed return over 10 episodes below -700 before 12000 training steps, above -400 after.
inline void expectSolvesPendulumSwingUp(Compensator& learner, const char* name) {
  const double before = evaluateOnPendulum(learner, 10, 99);
  trainOnPendulum(learner, 12000, 1);
  const double after = evaluateOnPendulum(learner, 10, 99);
  std::printf("%s pendulum: mean return over 10 episodes %.1f before, %.1f after 12000 steps\n", name, before, after);
  EXPECT_LT(before, -700.0);
  EXPECT_GT(after, -400.0);
}

}  // namespace asc_fish

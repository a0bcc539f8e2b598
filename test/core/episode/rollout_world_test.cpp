// Rollout in an EpisodeWorld: the model parameters, start offset, observation noise and command delay
// take effect for that episode only, and the nominal world is bit-identical to no world at all.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "asc_fish/core/episode/rollout.h"
#include "asc_fish/core/sim/world_params.h"
#include "support/rollout_fixture.h"

namespace asc_fish {
namespace {

class RolloutWorldTest : public RolloutFixture {
 protected:
  EpisodeWorld nominal() const { return nominalWorld(worldParamsOf(*sim_->model())); }
};

std::vector<TrajectoryRow> trajectoryOf(Rollout& r, const CpgParams& p, const EpisodeWorld* w,
                                        const CompensatorFn& comp = nullptr) {
  Rollout::Options o;
  o.record_trajectory = true;
  o.world = w;
  o.compensator = comp;
  return r.run(p, o).trajectory;
}

void expectSame(const std::vector<TrajectoryRow>& a, const std::vector<TrajectoryRow>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].state.pose.x, b[i].state.pose.x) << i;
    ASSERT_EQ(a[i].state.pose.yaw, b[i].state.pose.yaw) << i;
    ASSERT_EQ(a[i].state.energy, b[i].state.energy) << i;
    ASSERT_EQ(a[i].command, b[i].command) << i;
  }
}

TEST_F(RolloutWorldTest, NominalWorldIsBitIdenticalToNoWorld) {
  Rollout r(*sim_, shortTask(4.0));
  const auto plain = trajectoryOf(r, hand_, nullptr);
  const EpisodeWorld w = nominal();
  expectSame(trajectoryOf(r, hand_, &w), plain);
}

TEST_F(RolloutWorldTest, WorldParamsActForOneEpisodeAndTheModelIsRestored) {
  Rollout r(*sim_, shortTask(4.0));
  const auto before = trajectoryOf(r, hand_, nullptr);
  EpisodeWorld w = nominal();
  w.params.kp *= 0.75;
  w.params.mass_scale = 1.1;
  w.params.fin_fluid[0] *= 1.2;
  const RolloutResult soft = [&] {
    Rollout::Options o;
    o.world = &w;
    return r.run(hand_, o);
  }();
  const RolloutResult nominal_result = r.run(hand_);
  // A softer servo lags its command and swims a different path with a different energy.
  EXPECT_NE(soft.metrics.energy_j, nominal_result.metrics.energy_j);
  EXPECT_NE(soft.metrics.progress_m, nominal_result.metrics.progress_m);
  // The model is the nominal one again, field for field.
  const mjModel& m = *r.sim().model();
  const mjModel& base = r.nominalModel();
  for (int a = 0; a < m.nu; ++a) {
    EXPECT_EQ(m.actuator_gainprm[mjNGAIN * a], base.actuator_gainprm[mjNGAIN * a]);
    EXPECT_EQ(m.actuator_biasprm[mjNBIAS * a + 1], base.actuator_biasprm[mjNBIAS * a + 1]);
  }
  for (int b = 0; b < m.nbody; ++b) EXPECT_EQ(m.body_mass[b], base.body_mass[b]);
  expectSame(trajectoryOf(r, hand_, nullptr), before);
}

TEST_F(RolloutWorldTest, ACurrentPushesTheFishDownstream) {
  Rollout r(*sim_, shortTask(4.0));
  EpisodeWorld w = nominal();
  w.params.wind = {0.0, 0.03, 0.0};  // water flowing to +y, across task 1's path
  Rollout::Options o;
  o.record_trajectory = true;
  o.world = &w;
  const double drifted = r.run(hand_, o).trajectory.back().state.pose.y;
  o.world = nullptr;
  const double straight = r.run(hand_, o).trajectory.back().state.pose.y;
  // 3 cm/s for 4 s carries a passive body up to 12 cm; the swimming fish is carried a good part.
  EXPECT_GT(drifted - straight, 0.03) << drifted << " vs " << straight;
}

TEST_F(RolloutWorldTest, StartOffsetMovesTheStartPose) {
  Rollout r(*sim_, shortTask(1.0));
  EpisodeWorld w = nominal();
  w.start_offset = Pose2D{0.05, -0.03, 0.1};
  const auto rows = trajectoryOf(r, hand_, &w);
  const Pose2D start = shortTask(1.0).start;
  EXPECT_NEAR(rows.front().state.pose.x, start.x + 0.05, 1e-9);
  EXPECT_NEAR(rows.front().state.pose.y, start.y - 0.03, 1e-9);
  EXPECT_NEAR(rows.front().state.pose.yaw, start.yaw + 0.1, 1e-9);
}

TEST_F(RolloutWorldTest, DelayShiftsTheServoCommandsByWholeTicks) {
  Rollout r(*sim_, shortTask(2.0));
  const auto prompt = trajectoryOf(r, hand_, nullptr);
  for (int d : {1, 2}) {
    EpisodeWorld w = nominal();
    w.params.command_delay_ticks = d;
    const auto late = trajectoryOf(r, hand_, &w);
    ASSERT_EQ(late.size(), prompt.size());
    // Without a compensator the mux's output does not depend on the state, so the delayed
    // commands are the prompt ones shifted by d ticks, the safe pose of tick 0 before them.
    for (size_t k = 0; k + 1 < late.size(); ++k) {
      const size_t src = k >= static_cast<size_t>(d) ? k - d : 0;
      ASSERT_EQ(late[k].command, prompt[src].command) << "d=" << d << " k=" << k;
    }
    EXPECT_NE(late.back().state.pose.x, prompt.back().state.pose.x);
  }
}

TEST_F(RolloutWorldTest, CompensatorSeesSeededNoiseAndTheTaskSeesTheTruth) {
  Rollout r(*sim_, shortTask(1.0));
  EpisodeWorld w = nominal();
  w.noise.heading = 0.05;
  w.noise.joint_angle = 0.01;
  w.noise_seed = 42;
  auto seen = [&](const EpisodeWorld* world) {
    std::vector<double> yaw_seen, yaw_true;
    Rollout::Options o;
    o.world = world;
    o.compensator = [&](const FishState& s, const Eigen::Vector2d&, const JointVector&) {
      yaw_seen.push_back(s.pose.yaw);
      return JointVector::Zero().eval();
    };
    o.on_tick = [&](const RolloutTick& t) { yaw_true.push_back(t.before->pose.yaw); };
    r.run(hand_, o);
    return std::make_pair(yaw_seen, yaw_true);
  };
  const auto [noisy, truth] = seen(&w);
  ASSERT_EQ(noisy.size(), truth.size());
  double sum_sq = 0.0;
  for (size_t i = 0; i < noisy.size(); ++i) sum_sq += std::pow(noisy[i] - truth[i], 2);
  const double rms = std::sqrt(sum_sq / noisy.size());
  EXPECT_GT(rms, 0.03);  // std 0.05 over 50 ticks
  EXPECT_LT(rms, 0.08);
  // The same seed gives the same noise; another seed another.
  EXPECT_EQ(seen(&w).first, noisy);
  w.noise_seed = 43;
  EXPECT_NE(seen(&w).first, noisy);
  // No noise: the compensator sees the exact state.
  const EpisodeWorld quiet = nominal();
  const auto [exact, truth2] = seen(&quiet);
  EXPECT_EQ(exact, truth2);
}

TEST_F(RolloutWorldTest, ModelIsRestoredWhenTheEpisodeThrows) {
  Rollout r(*sim_, shortTask(1.0));
  EpisodeWorld w = nominal();
  w.params.kp = 1.0;
  Rollout::Options o;
  o.world = &w;
  o.compensator = [](const FishState&, const Eigen::Vector2d&, const JointVector&) -> JointVector {
    throw std::runtime_error("policy failed");
  };
  EXPECT_THROW(r.run(hand_, o), std::runtime_error);
  EXPECT_EQ(r.sim().model()->actuator_gainprm[0], r.nominalModel().actuator_gainprm[0]);
  // A refused world is refused before anything is changed.
  w.params.kp = -1.0;
  o.compensator = nullptr;
  EXPECT_THROW(r.run(hand_, o), std::invalid_argument);
  EXPECT_EQ(r.sim().model()->actuator_gainprm[0], r.nominalModel().actuator_gainprm[0]);
}

}  // namespace
}  // namespace asc_fish

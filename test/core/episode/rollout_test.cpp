// Rollout: an in-process episode of the real fish model with the CPG, a compensator hook and a task.
#include "asc_fish/core/episode/rollout.h"

#include <yaml-cpp/yaml.h>

#include "asc_fish/core/sim/trajectory_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <thread>

#include "asc_fish/core/servo/servo_mux_config.h"
#include "support/rollout_fixture.h"

namespace asc_fish {
namespace {

const std::string kConfig = std::string(ASC_FISH_SOURCE_DIR) + "/config/";

using RolloutTest = RolloutFixture;

TEST_F(RolloutTest, HandGaitSwimsTowardsTheTarget) {
  Rollout r(*sim_, shortTask(10.0));
  int ticks = 0;
  double score = 0.0;
  Rollout::Options o;
  o.on_tick = [&](const RolloutTick& t) {
    EXPECT_EQ(t.step, ticks);
    if (t.step == 0) {
      // The mux restarts at its safe pose with each episode and first moves at tick 1.
      EXPECT_EQ(t.applied, JointVector::Zero());
      EXPECT_EQ(t.mux_mode, MuxMode::kCpgOnly);
    } else if (t.step > 5) {
      // The hand gait is well within the rated speed once the first ticks have caught up with it.
      // No compensator: the CPG alone (to the rounding of the limiter's position + (goal - position)).
      EXPECT_LT((t.applied - t.cpg_command).cwiseAbs().maxCoeff(), 1e-15) << "tick " << t.step;
    }
    score += t.task.reward.reward / 500.0;
    ++ticks;
  };
  const EpisodeMetrics m = r.run(hand_, o).metrics;
  EXPECT_EQ(m.reason, DoneReason::kTimeLimit);
  EXPECT_EQ(m.steps, 500);
  EXPECT_EQ(ticks, 500);
  EXPECT_NEAR(m.duration_s, 10.0, 1e-9);
  EXPECT_GT(m.speed_mps, 0.1);  // the hand gait swims nose first at about 0.19 m/s once running
  EXPECT_LT(m.speed_mps, 0.3);
  EXPECT_GT(m.energy_j, 1.0);
  EXPECT_NEAR(m.score, score, 1e-9);
  EXPECT_LT(m.deviation_pct, 100.0);
}

TEST_F(RolloutTest, RepeatableAndIndependentOfTheThreadThatRunsIt) {
  Rollout a(*sim_, shortTask(4.0));
  const EpisodeMetrics m1 = a.run(hand_).metrics;
  const EpisodeMetrics m2 = a.run(hand_).metrics;  // reset really resets
  EpisodeMetrics m3;
  std::thread t([&] {
    Rollout b(*sim_, shortTask(4.0));
    m3 = b.run(hand_).metrics;
  });
  t.join();
  EXPECT_EQ(m1.score, m2.score);
  EXPECT_EQ(m1.score, m3.score);
  EXPECT_EQ(m1.energy_j, m3.energy_j);
}

TEST_F(RolloutTest, TheServoMuxGuardsTheSum) {
  // K_l 0.03 (the default mux): the compensation is clamped to +-K_l before it is added, the sum to
  // the joint limits, and each step to max_speed * dt.
  Rollout r(*sim_, shortTask(1.0));
  Rollout::Options o;
  Eigen::Vector2d seenTarget(0, 0);
  o.compensator = [&](const FishState&, const Eigen::Vector2d& target, const JointVector& u_g) {
    seenTarget = target;
    JointVector u;
    u << 0.01, -0.01, 2.0, -2.0;
    return JointVector(u + 0.0 * u_g);
  };
  const double k_l = r.mux().config().compensation_limit;
  const double max_step = 6.0 * 0.02;
  JointVector previous = JointVector::Zero();
  int ticks = 0;
  o.on_tick = [&](const RolloutTick& t) {
    ++ticks;
    EXPECT_EQ(t.mux_mode, MuxMode::kNormal);
    JointVector expected;
    expected << t.cpg_command(0) + 0.01, t.cpg_command(1) - 0.01, t.cpg_command(2) + k_l,
        t.cpg_command(3) - k_l;
    if (t.step == 0) {
      EXPECT_EQ(t.applied, JointVector::Zero());
    } else {
      for (int j = 0; j < kNumJoints; ++j) {
        const double want = std::clamp(expected(j), previous(j) - max_step, previous(j) + max_step);
        EXPECT_NEAR(t.applied(j), want, 1e-15) << "tick " << t.step << " joint " << j;
      }
    }
    previous = t.applied;
  };
  r.run(hand_, o);
  EXPECT_EQ(ticks, 50);
  EXPECT_EQ(seenTarget, Eigen::Vector2d(4.0, 0.0));
}

TEST_F(RolloutTest, RateLimitAndJointLimitsComeFromTheMuxConfig) {
  ServoMuxConfig slow;
  slow.limits.max_speed = JointVector::Constant(0.5);  // rad/s: 0.01 rad per tick
  slow.limits.upper = JointVector::Constant(0.05);
  slow.safe_pose = JointVector::Constant(0.02);
  Rollout r(*sim_, shortTask(1.0), HopfCpg::Options{}, slow);
  Rollout::Options o;
  o.record_trajectory = true;
  const RolloutResult res = r.run(hand_, o);
  ASSERT_EQ(res.trajectory.size(), 51u);
  EXPECT_EQ(res.trajectory[0].command, JointVector::Constant(0.02));  // the safe pose at tick 0
  bool limited = false;
  for (std::size_t k = 1; k + 1 < res.trajectory.size(); ++k) {
    const JointVector step = res.trajectory[k].command - res.trajectory[k - 1].command;
    EXPECT_LE(step.cwiseAbs().maxCoeff(), 0.01 + 1e-15) << "tick " << k;
    EXPECT_LE(res.trajectory[k].command.maxCoeff(), 0.05);
    limited = limited || step.cwiseAbs().maxCoeff() > 0.01 - 1e-12;
  }
  EXPECT_TRUE(limited) << "the hand gait is faster than 0.5 rad/s, the limit must bind";
  // The same Rollout run twice restarts the mux: identical episodes.
  const RolloutResult again = r.run(hand_, o);
  EXPECT_EQ(again.trajectory.back().state.pose.x, res.trajectory.back().state.pose.x);
}

TEST_F(RolloutTest, RefusesABadMuxConfig) {
  ServoMuxConfig bad;
  bad.compensation_limit = -1.0;
  EXPECT_THROW(Rollout(*sim_, shortTask(1.0), HopfCpg::Options{}, bad), std::invalid_argument);
}

TEST(ServoMuxConfigYaml, TheShippedFileIsTheDefaultRolloutMux) {
  const ServoMuxConfig file = loadServoMuxConfig(kConfig + "servo_mux.yaml");
  const ServoMuxConfig def;
  EXPECT_EQ(file.compensation_limit, def.compensation_limit);
  EXPECT_EQ(file.cpg_timeout, def.cpg_timeout);
  EXPECT_EQ(file.compensation_timeout, def.compensation_timeout);
  EXPECT_EQ(file.safe_pose, def.safe_pose);
  EXPECT_EQ(file.limits.max_speed, def.limits.max_speed);
  EXPECT_EQ(file.limits.max_dt, def.limits.max_dt);
  // The file writes 50 deg with 7 decimals.
  EXPECT_LT((file.limits.lower - def.limits.lower).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_LT((file.limits.upper - def.limits.upper).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_EQ(file.cpg_timeout_action, def.cpg_timeout_action);
  EXPECT_FALSE(file.restart_on_clock_jump);
}

TEST(ServoMuxConfigYaml, ReadsEveryKeyAndKeepsDefaultsForMissingOnes) {
  const ServoMuxConfig c = servoMuxConfigFromYaml(
      YAML::Load("{compensation_limit: 0.01, cpg_timeout: 0.5, cpg_timeout_action: hold, "
                 "safe_pose: [0.1, 0, 0, -0.1], max_speed: [1, 2, 3, 4], max_dt: 0.05, "
                 "restart_on_clock_jump: true, trigger: cpg}"),
      "test");
  EXPECT_EQ(c.compensation_limit, 0.01);
  EXPECT_EQ(c.cpg_timeout, 0.5);
  EXPECT_EQ(c.compensation_timeout, ServoMuxConfig{}.compensation_timeout);
  EXPECT_EQ(c.cpg_timeout_action, ServoMuxConfig::TimeoutAction::kHold);
  EXPECT_EQ(c.safe_pose(3), -0.1);
  EXPECT_EQ(c.limits.max_speed(2), 3.0);
  EXPECT_EQ(c.limits.max_dt, 0.05);
  EXPECT_TRUE(c.restart_on_clock_jump);
}

TEST(ServoMuxConfigYaml, RefusesBadValuesNamingTheKey) {
  const auto message = [](const std::string& yaml) {
    try {
      servoMuxConfigFromYaml(YAML::Load(yaml), "mux.yaml");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_THAT(message("{compensation_limit: .nan}"), ::testing::HasSubstr("compensation_limit"));
  EXPECT_THAT(message("{compensation_limit: -0.1}"), ::testing::HasSubstr("compensation_limit"));
  EXPECT_THAT(message("{cpg_timeout: abc}"), ::testing::HasSubstr("cpg_timeout"));
  EXPECT_THAT(message("{max_speed: [1, 2, 3]}"), ::testing::HasSubstr("max_speed"));
  EXPECT_THAT(message("{max_speed: [1, 2, 3, 0]}"), ::testing::HasSubstr("max_speed"));
  EXPECT_THAT(message("{upper_limits: [1, 1, 1, 1]}"), ::testing::HasSubstr("limits"));
  EXPECT_THAT(message("{safe_pose: [0, 0, .inf, 0]}"), ::testing::HasSubstr("safe_pose"));
  EXPECT_THAT(message("{cpg_timeout_action: stop}"), ::testing::HasSubstr("cpg_timeout_action"));
  EXPECT_THAT(message("{restart_on_clock_jump: maybe}"), ::testing::HasSubstr("restart_on_clock_jump"));
  EXPECT_THAT(message("[1, 2]"), ::testing::HasSubstr("mux.yaml"));
  EXPECT_THROW(loadServoMuxConfig("/nonexistent/servo_mux.yaml"), std::invalid_argument);
}

TEST_F(RolloutTest, NonFiniteCompensationIsRefused) {
  Rollout r(*sim_, shortTask(1.0));
  Rollout::Options o;
  o.compensator = [](const FishState&, const Eigen::Vector2d&, const JointVector&) {
    JointVector u = JointVector::Zero();
    u(2) = std::numeric_limits<double>::quiet_NaN();
    return u;
  };
  try {
    r.run(hand_, o);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("joint3"));
  }
}

TEST_F(RolloutTest, TrajectoryFollowsTheSharedFormat) {
  Rollout r(*sim_, shortTask(1.0));
  Rollout::Options o;
  o.record_trajectory = true;
  const RolloutResult res = r.run(hand_, o);
  ASSERT_EQ(res.trajectory.size(), 51u);  // 50 ticks + the final state
  EXPECT_EQ(res.trajectory.front().state.time, 0.0);
  EXPECT_NEAR(res.trajectory.back().state.time, 1.0, 1e-9);
  std::ostringstream csv;
  writeTrajectoryCsv(csv, res.trajectory);
  std::istringstream lines(csv.str());
  std::string header, row;
  std::getline(lines, header);
  EXPECT_EQ(header, "t,x,y,yaw,q1,q2,q3,q4,dq1,dq2,dq3,dq4,tau1,tau2,tau3,tau4,energy,cmd1,cmd2,cmd3,cmd4");
  std::getline(lines, row);
  EXPECT_EQ(std::count(row.begin(), row.end(), ','), 20);
  // The strict reader of the same format takes it back.
  const auto samples = parseTrajectoryCsv(csv.str(), "rollout");
  ASSERT_EQ(samples.size(), res.trajectory.size());
  EXPECT_NEAR(samples.back().pose.x, res.trajectory.back().state.pose.x, 1e-8);
  const std::string path = ::testing::TempDir() + "rollout_test_trajectory.csv";
  writeTrajectoryCsv(path, res.trajectory);
  std::ifstream f(path);
  std::stringstream back;
  back << f.rdbuf();
  EXPECT_EQ(back.str(), csv.str());
  std::remove(path.c_str());
}

TEST_F(RolloutTest, RefusesBadParameters) {
  Rollout r(*sim_, shortTask(1.0));
  CpgParams p = hand_;
  p.amplitude(0) = 1.0;
  EXPECT_THROW(r.run(p), CpgParamError);
}

}  // namespace
}  // namespace asc_fish

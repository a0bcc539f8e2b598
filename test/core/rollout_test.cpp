// Rollout: an in-process episode of the real fish model with the CPG, a compensator hook and a task.
#include "asc_fish/core/rollout.h"

#include "asc_fish/core/trajectory_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <thread>

namespace asc_fish {
namespace {

const std::string kConfig = std::string(ASC_FISH_SOURCE_DIR) + "/config/";

class RolloutTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { sim_ = new FishSim(defaultModelPath()); }
  static void TearDownTestSuite() { delete sim_; }
  static TaskSpec shortTask(double seconds) {
    TaskSpec t = loadTaskSpec(kConfig + "task1.yaml");
    t.time_limit = seconds;
    return t;
  }
  static FishSim* sim_;
  const CpgParams hand_ = loadCpgParams(kConfig + "cpg_hand_gait.yaml");
};
FishSim* RolloutTest::sim_ = nullptr;

TEST_F(RolloutTest, HandGaitSwimsTowardsTheTarget) {
  Rollout r(*sim_, shortTask(10.0));
  int ticks = 0;
  double score = 0.0;
  Rollout::Options o;
  o.on_tick = [&](const RolloutTick& t) {
    EXPECT_EQ(t.step, ticks);
    EXPECT_EQ(t.applied, t.cpg_command);  // no compensator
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

TEST_F(RolloutTest, CompensationIsAddedAndTheSumClamped) {
  Rollout r(*sim_, shortTask(1.0));
  Rollout::Options o;
  Eigen::Vector2d seenTarget(0, 0);
  o.compensator = [&](const FishState&, const Eigen::Vector2d& target, const JointVector& u_g) {
    seenTarget = target;
    JointVector u;
    u << 0.1, -0.1, 2.0, -2.0;
    return JointVector(u + 0.0 * u_g);
  };
  o.on_tick = [&](const RolloutTick& t) {
    EXPECT_NEAR(t.applied(0), std::clamp(t.cpg_command(0) + 0.1, -kJointLimit, kJointLimit), 1e-15);
    EXPECT_NEAR(t.applied(1), t.cpg_command(1) - 0.1, 1e-15);
    EXPECT_EQ(t.applied(2), kJointLimit);
    EXPECT_EQ(t.applied(3), -kJointLimit);
  };
  r.run(hand_, o);
  EXPECT_EQ(seenTarget, Eigen::Vector2d(4.0, 0.0));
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

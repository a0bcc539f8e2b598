// The reference heading law: it turns the fish towards the target, within its limit.
#include <gtest/gtest.h>

#include "asc_fish/core/cpg/cpg_params.h"
#include "asc_fish/core/episode/heading_feedback.h"
#include "asc_fish/core/episode/rollout.h"
#include "asc_fish/core/servo/servo_mux_config.h"

using namespace asc_fish;

TEST(HeadingFeedback, SignAndClamp) {
  FishState s;
  s.pose = {0.0, 0.0, 0.0};
  // Target to the left (theta_e = +pi/4): a negative offset, which turns the fish counter-clockwise.
  EXPECT_NEAR(headingFeedback(s, {1.0, 1.0}, 0.01, 0.02)(0), -0.01 * M_PI / 4, 1e-12);
  EXPECT_EQ(headingFeedback(s, {1.0, -5.0}, 1.0, 0.02)(3), 0.02);
  EXPECT_EQ(headingFeedback(s, {1.0, 0.0}, 1.0, 0.02)(2), 0.0);
  EXPECT_THROW(headingFeedback(s, {1.0, 0.0}, -1.0, 0.02), std::invalid_argument);
  EXPECT_THROW(headingFeedback(s, {1.0, 0.0}, 1.0, NAN), std::invalid_argument);
}

TEST(HeadingFeedback, SteersBackAFishStartedTenDegreesOff) {
  // Task 1 with the hand gait started 10 deg off: open loop it ends well off the line y = 0; the
  // law within K_l = 0.02 rad brings it back much closer.
  const FishSim sim(defaultModelPath());
  TaskSpec task = loadTaskSpec(std::string(ASC_FISH_SOURCE_DIR) + "/config/task1.yaml");
  task.start.yaw = 10.0 * M_PI / 180.0;
  ServoMuxConfig mux;
  Rollout rollout(sim, task, HopfCpg::Options{}, mux);
  const CpgParams hand = loadCpgParams(std::string(ASC_FISH_SOURCE_DIR) + "/config/cpg_hand_gait.yaml");
  const RolloutResult open = rollout.run(hand, {});
  Rollout::Options o;
  o.compensator = [](const FishState& s, const Eigen::Vector2d& target, const JointVector&) {
    return headingFeedback(s, target, 0.05, 0.02);
  };
  const RolloutResult closed = rollout.run(hand, o);
  EXPECT_LT(closed.metrics.deviation_pct, 0.5 * open.metrics.deviation_pct)
      << "open " << open.metrics.deviation_pct << " %, closed " << closed.metrics.deviation_pct << " %";
}

#include "asc_fish/core/learning/compensator_observation.h"
#include "asc_fish/core/episode/reward.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace asc_fish {
namespace {

FishState stateAt(double x, double y, double yaw) {
  FishState s;
  s.pose = {x, y, yaw};
  return s;
}

TEST(CompensatorObservation, HandComputedCase) {
  // Fish at (1, 1) heading +x, target at (1, 3): 2 m away, straight to the left (theta_e = +pi/2).
  FishState s = stateAt(1.0, 1.0, 0.0);
  s.v_forward = 0.1;
  s.v_lateral = -0.04;
  s.yaw_rate = 0.5;
  s.q << kJointLimit, -kJointLimit / 2, 0.0, 0.1;
  s.dq << 5.0, -10.0, 0.0, 1.0;
  JointVector cmd;
  cmd << 0.2, -0.2, kJointLimit, 0.0;
  const Eigen::VectorXd o = compensatorObservation(s, Eigen::Vector2d(1.0, 3.0), cmd);
  ASSERT_EQ(o.size(), kCompensatorObsDim);
  Eigen::VectorXd expected(kCompensatorObsDim);
  expected << 2.0 / 4.0, 0.0, 1.0, 0.5, -0.2, 0.25,  //
      1.0, -0.5, 0.0, 0.1 / kJointLimit,             //
      0.5, -1.0, 0.0, 0.1,                           //
      0.2 / kJointLimit, -0.2 / kJointLimit, 1.0, 0.0;
  EXPECT_TRUE(o.isApprox(expected, 1e-12)) << o.transpose();
}

TEST(CompensatorObservation, HeadingErrorWrapsAndIsSigned) {
  // Heading 3 rad, target bearing about -3.04 rad: the error is about +0.24, not -6.04.
  EXPECT_NEAR(headingError({0, 0, 3.0}, Eigen::Vector2d(-1.0, -0.1)),
              std::atan2(-0.1, -1.0) + 2 * M_PI - 3.0, 1e-12);
  EXPECT_NEAR(headingError({0, 0, 0.0}, Eigen::Vector2d(1.0, -1.0)), -M_PI / 4, 1e-12);
  EXPECT_NEAR(headingError({0, 0, M_PI / 2}, Eigen::Vector2d(0.0, 5.0)), 0.0, 1e-12);
  EXPECT_NEAR(std::abs(headingError({0, 0, 0.0}, Eigen::Vector2d(-1.0, 0.0))), M_PI, 1e-12);
  EXPECT_EQ(headingError({2, 2, 1.0}, Eigen::Vector2d(2.0, 2.0)), 0.0);
  const Eigen::VectorXd o = compensatorObservation(stateAt(0, 0, 2 * M_PI + 0.3),
                                                   Eigen::Vector2d(4.0, 0.0), JointVector::Zero());
  EXPECT_NEAR(o[1], std::cos(-0.3), 1e-12);
  EXPECT_NEAR(o[2], std::sin(-0.3), 1e-12);
  EXPECT_NEAR(o[0], 1.0, 1e-12);
}

TEST(CompensatorObservation, NonFiniteInputsAreNamedAndRefused) {
  const Eigen::Vector2d target(4.0, 0.0);
  FishState s = stateAt(0, 0, 0);
  EXPECT_EQ(firstNonFiniteInput(s, target, JointVector::Zero()), "");
  s.dq[2] = std::nan("");
  EXPECT_EQ(firstNonFiniteInput(s, target, JointVector::Zero()), "state.dq[2]");
  try {
    compensatorObservation(s, target, JointVector::Zero());
    FAIL() << "NaN accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("state.dq[2]"));
  }
  s = stateAt(0, 0, 0);
  JointVector cmd = JointVector::Zero();
  cmd[0] = INFINITY;
  EXPECT_THROW(compensatorObservation(s, target, cmd), std::invalid_argument);
  EXPECT_THROW(compensatorObservation(s, Eigen::Vector2d(NAN, 0), JointVector::Zero()),
               std::invalid_argument);
  s.pose.yaw = -INFINITY;
  EXPECT_EQ(firstNonFiniteInput(s, target, JointVector::Zero()), "state.pose.yaw");
}

TEST(CompensatorReward, IsEquationSeven) {
  // Heading straight at the target at 0.3 m/s with the cap at 0.2: speed term 0.2; power
  // |0.5 * 2| + |-0.1 * 3| = 1.3 W; beta 0.1.
  FishState s = stateAt(0, 0, 0);
  s.vx_world = s.v_forward = 0.3;
  s.tau << 0.5, -0.1, 0.0, 0.0;
  s.dq << 2.0, 3.0, 0.0, 5.0;
  EXPECT_NEAR(compensatorReward(s, Eigen::Vector2d(4, 0), 0.2, 0.1), 0.2 - 0.13, 1e-12);
  // Target behind: the speed term is negative; under the cap the speed itself counts.
  s.vx_world = s.v_forward = 0.1;
  EXPECT_NEAR(compensatorReward(s, Eigen::Vector2d(-4, 0), 0.2, 0.0), -0.1, 1e-12);
  // Speed along the heading (core Reward's v_m): sideways at 0.1 towards a target on the left.
  s.vx_world = s.v_forward = 0.0;
  s.vy_world = s.v_lateral = 0.1;
  EXPECT_NEAR(compensatorReward(s, Eigen::Vector2d(0, 4), 0.2, 0.0), 0.0, 1e-12);  // cos(pi/2)
  EXPECT_THROW(compensatorReward(s, Eigen::Vector2d(4, 0), -0.1, 0.1), std::invalid_argument);
  EXPECT_THROW(compensatorReward(s, Eigen::Vector2d(4, 0), 0.2, NAN), std::invalid_argument);
  s.tau[3] = NAN;
  EXPECT_THROW(compensatorReward(s, Eigen::Vector2d(4, 0), 0.2, 0.1), std::invalid_argument);
}

TEST(CompensatorReward, WithTheTicksMeanPowerGivenItUsesThatInsteadOfTheInstantsPower) {
  FishState s = stateAt(0, 0, 0);
  s.vx_world = s.v_forward = 0.15;
  s.tau << 0.5, -0.1, 0.0, 0.0;
  s.dq << 2.0, 3.0, 0.0, 5.0;  // 1.3 W at this instant
  EXPECT_NEAR(compensatorReward(s, Eigen::Vector2d(4, 0), 0.2, 0.1, 0.4), 0.15 - 0.04, 1e-12);
  // The in-process trainer's Task reward for the same state and power: one eq. 7.
  EXPECT_NEAR(compensatorReward(s, Eigen::Vector2d(4, 0), 0.2, 0.1, 0.4),
              Reward(RewardParams{0.2, 0.1})(s, Eigen::Vector2d(4, 0), 0.4).reward, 1e-15);
  EXPECT_THROW(compensatorReward(s, Eigen::Vector2d(4, 0), 0.2, 0.1, NAN), std::invalid_argument);
}

}  // namespace
}  // namespace asc_fish

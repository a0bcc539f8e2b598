// Reward (eq. 7-8) against values computed by hand.
#include "asc_fish/core/episode/reward.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace asc_fish {
namespace {

FishState at(double x, double y, double yaw, double v) {
  FishState s;
  s.pose = {x, y, yaw};
  s.v_forward = v;
  return s;
}

const Eigen::Vector2d kTarget(4.0, 0.0);

TEST(Reward, HeadingStraightAtTheTargetBelowTheCap) {
  const Reward r({0.22, 0.05});
  const RewardTerms t = r(at(1.0, 0.0, 0.0, 0.15), kTarget, 1.0);
  EXPECT_DOUBLE_EQ(t.cos_heading_error, 1.0);
  EXPECT_DOUBLE_EQ(t.capped_speed, 0.15);
  EXPECT_DOUBLE_EQ(t.reward, 0.15 - 0.05 * 1.0);
}

TEST(Reward, SpeedAboveTheCapEarnsOnlyTheCap) {
  const Reward r({0.22, 0.05});
  EXPECT_DOUBLE_EQ(r(at(1.0, 0.0, 0.0, 0.30), kTarget, 2.0).reward, 0.22 - 0.1);
  EXPECT_DOUBLE_EQ(r(at(1.0, 0.0, 0.0, 0.22), kTarget, 2.0).reward, 0.22 - 0.1);
  EXPECT_DOUBLE_EQ(r(at(1.0, 0.0, 0.0, 0.30), kTarget, 0.0).reward,
                   r(at(1.0, 0.0, 0.0, 0.50), kTarget, 0.0).reward);
}

TEST(Reward, HeadingErrorScalesTheSpeedTerm) {
  const Reward r({0.22, 0.1});
  // Target at 60 deg to the left of the heading: cos = 0.5.
  const Eigen::Vector2d left60(1.0 + 2.0 * std::cos(M_PI / 3), 2.0 * std::sin(M_PI / 3));
  EXPECT_NEAR(r(at(1.0, 0.0, 0.0, 0.2), left60, 0.5).reward, 0.5 * 0.2 - 0.1 * 0.5, 1e-12);
  // Heading across the line to the target: no speed reward, only the power cost.
  EXPECT_NEAR(r(at(1.0, 0.0, M_PI / 2, 0.2), kTarget, 0.5).reward, -0.05, 1e-12);
  // Heading away and swimming forward: penalised.
  EXPECT_NEAR(r(at(1.0, 0.0, M_PI, 0.2), kTarget, 0.0).reward, -0.2, 1e-12);
  // The heading error is against the current position: same yaw, other side of the target.
  EXPECT_NEAR(r(at(5.0, 0.0, 0.0, 0.2), kTarget, 0.0).cos_heading_error, -1.0, 1e-12);
}

TEST(Reward, BackwardSpeedIsNotCappedFromBelow) {
  const Reward r({0.22, 0.0});
  EXPECT_DOUBLE_EQ(r(at(1.0, 0.0, 0.0, -0.1), kTarget, 0.0).reward, -0.1);
}

TEST(Reward, ServoPowerIsTheSumOfAbsoluteJointPowers) {
  FishState s;
  s.tau << 1.0, -2.0, 0.5, 0.0;
  s.dq << 0.5, 1.0, -2.0, 3.0;
  EXPECT_DOUBLE_EQ(servoPower(s), 0.5 + 2.0 + 1.0 + 0.0);
}

TEST(Reward, RefusesBadParametersNamingThem) {
  using ::testing::HasSubstr;
  auto msg = [](RewardParams p) {
    try {
      Reward r(p);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_THAT(msg({0.0, 0.05}), HasSubstr("v_cap"));
  EXPECT_THAT(msg({std::numeric_limits<double>::quiet_NaN(), 0.05}), HasSubstr("v_cap"));
  EXPECT_THAT(msg({0.2, -1.0}), HasSubstr("beta = -1"));
  EXPECT_THAT(msg({0.2, std::numeric_limits<double>::infinity()}), HasSubstr("beta"));
}

}  // namespace
}  // namespace asc_fish

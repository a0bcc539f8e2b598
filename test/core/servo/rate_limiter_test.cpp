#include "asc_fish/core/servo/rate_limiter.h"

#include <gtest/gtest.h>

#include <limits>

namespace asc_fish {
namespace {

TEST(RateLimiter, StepsTowardTheTargetAtMostMaxSpeedTimesDt) {
  JointLimits l;
  l.max_speed = JointVector(1.0, 2.0, 3.0, 4.0);
  RateLimiter r(l);
  const JointVector out = r.step(JointVector::Constant(0.5), 0.1);
  EXPECT_TRUE(out.isApprox(JointVector(0.1, 0.2, 0.3, 0.4)));
  EXPECT_TRUE(r.step(JointVector::Constant(0.5), 0.1).isApprox(JointVector(0.2, 0.4, 0.5, 0.5)));
}

TEST(RateLimiter, DtIsClampedAndBadDtOrTargetHolds) {
  JointLimits l;
  l.max_speed = JointVector::Constant(1.0);
  l.max_dt = 0.05;
  RateLimiter r(l);
  EXPECT_NEAR(r.step(JointVector::Constant(0.5), 3.0)[0], 0.05, 1e-15);
  EXPECT_NEAR(r.step(JointVector::Constant(0.5), -3.0)[0], 0.05, 1e-15);
  EXPECT_NEAR(r.step(JointVector::Constant(0.5), std::numeric_limits<double>::quiet_NaN())[0], 0.05,
              1e-15);
  JointVector t = JointVector::Constant(0.5);
  t[1] = std::numeric_limits<double>::quiet_NaN();
  const JointVector out = r.step(t, 0.01);
  EXPECT_NEAR(out[0], 0.06, 1e-15);
  EXPECT_NEAR(out[1], 0.05, 1e-15);
}

TEST(RateLimiter, ResetIsClampedIntoTheLimits) {
  RateLimiter r(JointLimits{});
  JointVector p(5.0, -5.0, std::numeric_limits<double>::infinity(), 0.2);
  r.reset(p);
  EXPECT_DOUBLE_EQ(r.position()[0], kJointLimit);
  EXPECT_DOUBLE_EQ(r.position()[1], -kJointLimit);
  EXPECT_DOUBLE_EQ(r.position()[2], 0.0);
  EXPECT_DOUBLE_EQ(r.position()[3], 0.2);
}

}  // namespace
}  // namespace asc_fish

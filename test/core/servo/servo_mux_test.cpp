#include "asc_fish/core/servo/servo_mux.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace asc_fish {
namespace {

const std::vector<std::string> kNames{"joint1", "joint2", "joint3", "joint4"};

std::vector<double> vec(const JointVector& q) { return {q[0], q[1], q[2], q[3]}; }

// A mux whose rate limit never binds in these tests unless a test says otherwise.
ServoMuxConfig fastConfig() {
  ServoMuxConfig c;
  c.limits.max_speed = JointVector::Constant(1000.0);
  c.compensation_limit = 0.03;
  c.cpg_timeout = 0.1;
  c.compensation_timeout = 0.05;
  return c;
}

TEST(ServoMux, OutputIsCpgPlusCompensation) {
  ServoMux mux(fastConfig());
  const JointVector g(0.1, -0.2, 0.3, -0.4);
  const JointVector l(0.01, 0.02, -0.03, 0.0);
  ASSERT_FALSE(mux.submitCpg(kNames, vec(g), 1.0));
  ASSERT_FALSE(mux.submitCompensation(kNames, vec(l), 1.0));
  mux.update(0.98);  // a first tick anchors dt
  const MuxOutput out = mux.update(1.0);
  EXPECT_EQ(out.mode, MuxMode::kNormal);
  for (int j = 0; j < kNumJoints; ++j) EXPECT_DOUBLE_EQ(out.position[j], g[j] + l[j]) << j;
}

TEST(ServoMux, NamesInAnyOrderMapToTheirJoints) {
  ServoMux mux(fastConfig());
  ASSERT_FALSE(mux.submitCpg({"joint3", "joint1", "joint4", "joint2"}, {0.3, 0.1, 0.4, 0.2}, 1.0));
  mux.update(0.99);
  const MuxOutput out = mux.update(1.0);
  EXPECT_DOUBLE_EQ(out.position[0], 0.1);
  EXPECT_DOUBLE_EQ(out.position[1], 0.2);
  EXPECT_DOUBLE_EQ(out.position[2], 0.3);
  EXPECT_DOUBLE_EQ(out.position[3], 0.4);
}

TEST(ServoMux, CompensationIsClampedToKl) {
  ServoMux mux(fastConfig());
  ASSERT_FALSE(mux.submitCpg(kNames, {0.0, 0.0, 0.0, 0.0}, 1.0));
  ASSERT_FALSE(mux.submitCompensation(kNames, {0.5, -0.5, 0.02, -1e9}, 1.0));
  mux.update(0.99);
  const MuxOutput out = mux.update(1.0);
  EXPECT_DOUBLE_EQ(out.position[0], 0.03);
  EXPECT_DOUBLE_EQ(out.position[1], -0.03);
  EXPECT_DOUBLE_EQ(out.position[2], 0.02);
  EXPECT_DOUBLE_EQ(out.position[3], -0.03);
}

TEST(ServoMux, EachJointIsClampedToItsOwnLimits) {
  ServoMuxConfig c = fastConfig();
  c.limits.lower = JointVector(-kJointLimit, -0.5, -0.2, -kJointLimit);
  c.limits.upper = JointVector(kJointLimit, 0.5, 0.2, kJointLimit);
  ServoMux mux(c);
  ASSERT_FALSE(mux.submitCpg(kNames, {5.0, 5.0, -5.0, -0.3}, 1.0));
  ASSERT_FALSE(mux.submitCompensation(kNames, {0.03, 0.03, -0.03, 0.03}, 1.0));
  mux.update(0.99);
  const MuxOutput out = mux.update(1.0);
  EXPECT_DOUBLE_EQ(out.position[0], kJointLimit);
  EXPECT_DOUBLE_EQ(out.position[1], 0.5);
  EXPECT_DOUBLE_EQ(out.position[2], -0.2);
  EXPECT_DOUBLE_EQ(out.position[3], -0.27);
}

TEST(ServoMux, ChangePerTickIsLimitedByTheRatedSpeed) {
  ServoMuxConfig c = fastConfig();
  c.limits.max_speed = JointVector(1.0, 2.0, 4.0, 8.0);
  ServoMux mux(c);
  mux.update(0.0);
  ASSERT_FALSE(mux.submitCpg(kNames, {0.8, -0.8, 0.8, 0.05}, 0.02));
  const MuxOutput out = mux.update(0.02);
  EXPECT_NEAR(out.position[0], 0.02, 1e-12);
  EXPECT_NEAR(out.position[1], -0.04, 1e-12);
  EXPECT_NEAR(out.position[2], 0.08, 1e-12);
  EXPECT_NEAR(out.position[3], 0.05, 1e-12);  // within reach: no limit
  // Keeps going at the same speed on the next ticks until it arrives.
  ASSERT_FALSE(mux.submitCpg(kNames, {0.8, -0.8, 0.8, 0.05}, 0.04));
  EXPECT_NEAR(mux.update(0.04).position[0], 0.04, 1e-12);
}

TEST(ServoMux, LongGapBetweenTicksStillMovesOnlyOneStep) {
  ServoMuxConfig c = fastConfig();
  c.limits.max_speed = JointVector::Constant(1.0);
  c.limits.max_dt = 0.1;
  c.period = 0.05;
  c.cpg_timeout = 100.0;
  ServoMux mux(c);
  mux.update(0.0);
  ASSERT_FALSE(mux.submitCpg(kNames, {0.8, 0.8, 0.8, 0.8}, 10.0));
  EXPECT_NEAR(mux.update(10.0).position[0], 0.05, 1e-12);  // one period's worth
  c.period = 1.0;  // a period longer than max_dt: max_dt bounds it
  ServoMux slow(c);
  slow.update(0.0);
  ASSERT_FALSE(slow.submitCpg(kNames, {0.8, 0.8, 0.8, 0.8}, 10.0));
  EXPECT_NEAR(slow.update(10.0).position[0], 0.1, 1e-12);
}

TEST(ServoMux, ALateTickAfterTheCpgFellSilentMovesOnlyOnePeriodsWorth) {
  // What the node once did: its first tick 0.16 s after the CPG's last went (almost) all the way
  // to the safe pose in one message.
  ServoMuxConfig c;  // max_speed 6 rad/s, period 0.02 s: 0.12 rad per command at most
  ServoMux mux(c);
  mux.reset(JointVector::Constant(0.5));
  ASSERT_FALSE(mux.submitCpg(kNames, {0.5, 0.5, 0.5, 0.5}, 1.0));
  mux.update(1.0);
  const MuxOutput out = mux.ownTick(1.16);
  EXPECT_EQ(out.mode, MuxMode::kSafePose);
  EXPECT_NEAR(out.position[0], 0.5 - 6.0 * 0.02, 1e-12);
}

TEST(ServoMux, StaleCompensationCountsAsZero) {
  ServoMux mux(fastConfig());
  ASSERT_FALSE(mux.submitCompensation(kNames, {0.03, 0.03, 0.03, 0.03}, 1.0));
  ASSERT_FALSE(mux.submitCpg(kNames, {0.1, 0.1, 0.1, 0.1}, 1.0));
  EXPECT_EQ(mux.update(1.0).mode, MuxMode::kNormal);
  ASSERT_FALSE(mux.submitCpg(kNames, {0.1, 0.1, 0.1, 0.1}, 1.06));
  const MuxOutput out = mux.update(1.06);  // compensation 0.06 s old, timeout 0.05
  EXPECT_EQ(out.mode, MuxMode::kCpgOnly);
  EXPECT_DOUBLE_EQ(out.position[0], 0.1);
  EXPECT_EQ(mux.counters().compensation_timeouts, 1u);
}

TEST(ServoMux, StaleCpgGoesToSafePoseAtRatedSpeed) {
  ServoMuxConfig c = fastConfig();
  c.limits.max_speed = JointVector::Constant(1.0);
  c.period = 0.05;  // the ticks below
  c.safe_pose = JointVector(0.1, 0.0, 0.0, -0.1);
  ServoMux mux(c);
  mux.reset(JointVector::Constant(0.5));
  ASSERT_FALSE(mux.submitCpg(kNames, {0.5, 0.5, 0.5, 0.5}, 0.0));
  EXPECT_EQ(mux.update(0.0).mode, MuxMode::kCpgOnly);
  EXPECT_EQ(mux.update(0.1).mode, MuxMode::kCpgOnly);  // exactly at the timeout: still fresh
  MuxOutput out = mux.update(0.15);
  EXPECT_EQ(out.mode, MuxMode::kSafePose);
  EXPECT_NEAR(out.position[0], 0.45, 1e-12);  // 1 rad/s * 0.05 s toward 0.1
  EXPECT_EQ(mux.counters().cpg_timeouts, 1u);
  for (double t = 0.2; t < 2.0; t += 0.05) out = mux.update(t);
  EXPECT_TRUE(out.position.isApprox(c.safe_pose, 1e-12));
  EXPECT_EQ(mux.counters().cpg_timeouts, 1u);  // counted once per loss, not per tick
}

TEST(ServoMux, NoCpgYetMeansSafePose) {
  ServoMux mux(fastConfig());
  ASSERT_FALSE(mux.submitCompensation(kNames, {0.03, 0.03, 0.03, 0.03}, 0.0));
  const MuxOutput out = mux.update(0.0);
  EXPECT_EQ(out.mode, MuxMode::kSafePose);
  EXPECT_TRUE(out.position.isZero());
}

TEST(ServoMux, HoldActionKeepsTheLastOutputWhenCpgStops) {
  ServoMuxConfig c = fastConfig();
  c.cpg_timeout_action = ServoMuxConfig::TimeoutAction::kHold;
  ServoMux mux(c);
  ASSERT_FALSE(mux.submitCpg(kNames, {0.3, 0.2, 0.1, 0.0}, 0.0));
  mux.update(-0.01);
  mux.update(0.0);
  const MuxOutput out = mux.update(5.0);
  EXPECT_EQ(out.mode, MuxMode::kHold);
  EXPECT_DOUBLE_EQ(out.position[0], 0.3);
}

TEST(ServoMux, FutureStampedCommandIsNotFreshForever) {
  ServoMux mux(fastConfig());
  ASSERT_FALSE(mux.submitCpg(kNames, {0.3, 0.3, 0.3, 0.3}, 1000.0));
  EXPECT_EQ(mux.update(1.0).mode, MuxMode::kSafePose);
}

TEST(ServoMux, EstopGoesToSafePoseAndHoldsUntilReleased) {
  ServoMuxConfig c = fastConfig();
  c.limits.max_speed = JointVector::Constant(2.0);
  ServoMux mux(c);
  mux.reset(JointVector::Constant(0.4));
  mux.update(0.0);
  mux.setEstop(true);
  double t = 0.0;
  MuxOutput out;
  for (int i = 1; i <= 100; ++i) {
    t = 0.02 * i;
    ASSERT_FALSE(mux.submitCpg(kNames, {0.4, 0.4, 0.4, 0.4}, t));  // a live CPG does not override
    out = mux.update(t);
    EXPECT_EQ(out.mode, MuxMode::kEstop);
    if (i == 1) {
      EXPECT_NEAR(out.position[0], 0.36, 1e-12);  // at the rated speed, not a jump
    }
  }
  EXPECT_TRUE(out.position.isZero(1e-12));
  mux.setEstop(false);
  ASSERT_FALSE(mux.submitCpg(kNames, {0.4, 0.4, 0.4, 0.4}, t + 0.02));
  out = mux.update(t + 0.02);
  EXPECT_EQ(out.mode, MuxMode::kCpgOnly);
  EXPECT_NEAR(out.position[0], 0.04, 1e-12);
}

TEST(ServoMux, MalformedInputsAreRejectedCountedAndKeepThePrevious) {
  ServoMux mux(fastConfig());
  ASSERT_FALSE(mux.submitCpg(kNames, {0.1, 0.1, 0.1, 0.1}, 1.0));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(mux.submitCpg(kNames, {0.1, nan, 0.1, 0.1}, 1.0), RejectReason::kNonFinite);
  EXPECT_EQ(mux.submitCpg(kNames, {0.1, 0.1, -inf, 0.1}, 1.0), RejectReason::kNonFinite);
  EXPECT_EQ(mux.submitCpg(kNames, {0.1, 0.1, 0.1}, 1.0), RejectReason::kSizeMismatch);
  EXPECT_EQ(mux.submitCpg({"joint1", "joint2", "joint3"}, {0.1, 0.1, 0.1}, 1.0),
            RejectReason::kWrongLength);
  EXPECT_EQ(mux.submitCpg({"joint1", "joint2", "joint3", "joint5"}, {0, 0, 0, 0}, 1.0),
            RejectReason::kUnknownName);
  EXPECT_EQ(mux.submitCpg({"joint1", "joint2", "joint2", "joint4"}, {0, 0, 0, 0}, 1.0),
            RejectReason::kDuplicateName);
  EXPECT_EQ(mux.submitCpg(kNames, {0, 0, 0, 0}, nan), RejectReason::kBadStamp);
  EXPECT_EQ(mux.submitCompensation(kNames, {0, 0, 0, 0}, -1.0), RejectReason::kBadStamp);
  const auto& r = mux.counters().rejects;
  EXPECT_EQ(r[0][static_cast<int>(RejectReason::kNonFinite)], 2u);
  EXPECT_EQ(r[0][static_cast<int>(RejectReason::kSizeMismatch)], 1u);
  EXPECT_EQ(r[0][static_cast<int>(RejectReason::kWrongLength)], 1u);
  EXPECT_EQ(r[0][static_cast<int>(RejectReason::kUnknownName)], 1u);
  EXPECT_EQ(r[0][static_cast<int>(RejectReason::kDuplicateName)], 1u);
  EXPECT_EQ(r[0][static_cast<int>(RejectReason::kBadStamp)], 1u);
  EXPECT_EQ(r[1][static_cast<int>(RejectReason::kBadStamp)], 1u);
  EXPECT_EQ(mux.counters().totalRejects(InputSource::kCpg), 7u);
  EXPECT_EQ(mux.counters().accepted[0], 1u);
  mux.update(0.99);
  EXPECT_DOUBLE_EQ(mux.update(1.0).position[1], 0.1);  // the accepted command still drives
}

TEST(ServoMux, TimeGoingBackwardsHoldsForOneTick) {
  ServoMuxConfig c = fastConfig();
  c.limits.max_speed = JointVector::Constant(1.0);
  ServoMux mux(c);
  mux.update(1.0);
  ASSERT_FALSE(mux.submitCpg(kNames, {0.5, 0.5, 0.5, 0.5}, 1.0));
  const double before = mux.update(1.02).position[0];
  const MuxOutput out = mux.update(0.5);  // earlier than the previous tick
  EXPECT_DOUBLE_EQ(out.position[0], before);
  EXPECT_EQ(mux.counters().clock_jumps, 1u);
}

TEST(ServoMux, RestartOnClockJumpStartsOverAtTheSafePose) {
  ServoMuxConfig c = fastConfig();
  c.restart_on_clock_jump = true;
  ServoMux mux(c);
  ASSERT_FALSE(mux.submitCpg(kNames, {0.5, 0.5, 0.5, 0.5}, 3.0));
  mux.update(2.99);
  EXPECT_DOUBLE_EQ(mux.update(3.0).position[0], 0.5);
  const MuxOutput out = mux.update(0.0);  // the simulation was reset
  EXPECT_TRUE(out.position.isZero());
  EXPECT_EQ(out.mode, MuxMode::kSafePose);  // the pre-reset command is gone
}

TEST(ServoMux, HasCompensationForMatchesTheExactTick) {
  ServoMux mux(fastConfig());
  EXPECT_FALSE(mux.hasCompensationFor(0.5));
  ASSERT_FALSE(mux.submitCompensation(kNames, {0, 0, 0, 0}, 0.5));
  EXPECT_TRUE(mux.hasCompensationFor(0.5));
  EXPECT_FALSE(mux.hasCompensationFor(0.52));
}

TEST(ServoMux, NonFiniteTickTimeHoldsTheOutput) {
  ServoMux mux(fastConfig());
  ASSERT_FALSE(mux.submitCpg(kNames, {0.2, 0.2, 0.2, 0.2}, 1.0));
  mux.update(0.99);
  mux.update(1.0);
  const MuxOutput out = mux.update(std::numeric_limits<double>::quiet_NaN());
  EXPECT_DOUBLE_EQ(out.position[0], 0.2);
  EXPECT_EQ(mux.counters().bad_ticks, 1u);
}

TEST(ServoMuxConfig, BadValuesAreRefusedWithTheirName) {
  const auto refused = [](ServoMuxConfig c, const std::string& word) {
    const std::string err = c.validate();
    EXPECT_NE(err.find(word), std::string::npos) << "'" << err << "' should name " << word;
    EXPECT_THROW(ServoMux{c}, std::invalid_argument);
  };
  ServoMuxConfig c;
  EXPECT_EQ(c.validate(), "");
  c.compensation_limit = -0.1;
  refused(c, "compensation_limit");
  c = ServoMuxConfig{};
  c.cpg_timeout = 0.0;
  refused(c, "cpg_timeout");
  c = ServoMuxConfig{};
  c.compensation_timeout = std::numeric_limits<double>::infinity();
  refused(c, "compensation_timeout");
  c = ServoMuxConfig{};
  c.safe_pose[2] = 1.0;
  refused(c, "safe_pose of joint3");
  c = ServoMuxConfig{};
  c.limits.upper[1] = 1.2;  // beyond the fish's 50 deg
  refused(c, "joint2");
  c = ServoMuxConfig{};
  c.limits.max_speed[3] = 0.0;
  refused(c, "max_speed of joint4");
  c = ServoMuxConfig{};
  c.limits.lower[0] = 0.5;
  c.limits.upper[0] = 0.1;
  refused(c, "joint1");
  c = ServoMuxConfig{};
  c.limits.max_dt = -1.0;
  refused(c, "max_dt");
  c = ServoMuxConfig{};
  c.period = 0.0;
  refused(c, "period");
  c.period = std::numeric_limits<double>::quiet_NaN();
  refused(c, "period");
}

}  // namespace
}  // namespace asc_fish

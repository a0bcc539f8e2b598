// ServoMux's stamp rule (servo_mux.h): commands judged against the mux's own clock, so junk stamps
// are refused and never tick, while a real clock jump (the clock itself going back) still restarts.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>

#include "asc_fish/core/servo/servo_mux.h"

namespace asc_fish {
namespace {

const std::vector<std::string> kNames{"joint1", "joint2", "joint3", "joint4"};
constexpr double kPeriod = 0.02;
constexpr double kSpeed = 2.0;  // rad/s: one step is at most 0.04 rad

ServoMuxConfig simConfig() {
  ServoMuxConfig c;
  c.limits.max_speed = JointVector::Constant(kSpeed);
  c.period = kPeriod;
  c.cpg_timeout = 0.1;
  c.restart_on_clock_jump = true;  // as run.launch sets it in simulation
  return c;
}

// What servo_mux_node does with a CPG command that arrives at `clock`: the answer, and the tick.
struct Arrival {
  std::optional<RejectReason> reason;
  std::optional<MuxOutput> out;
};
Arrival arrive(ServoMux* mux, const std::vector<double>& q, double stamp, double clock) {
  Arrival a;
  a.reason = mux->submit(InputSource::kCpg, kNames, q, stamp, clock);
  if (mux->cpgTickDue(a.reason, stamp)) a.out = mux->update(stamp);
  return a;
}

// Swims the mux to `q` at 50 Hz with the clock on the stamps, from t0 for n ticks; the last stamp.
double swim(ServoMux* mux, const std::vector<double>& q, double t0, int n) {
  double t = t0;
  for (int k = 0; k < n; ++k, t += kPeriod) {
    const Arrival a = arrive(mux, q, t, t);
    EXPECT_FALSE(a.reason);
    EXPECT_TRUE(a.out);
  }
  return t - kPeriod;
}

double maxStep(const JointVector& a, const JointVector& b) { return (a - b).cwiseAbs().maxCoeff(); }

const std::vector<double> kSwing{0.4, -0.4, 0.4, -0.4};

TEST(ServoMuxStamp, ZeroStampedJunkIsRefusedAndNeverTicks) {
  ServoMux mux(simConfig());
  const double t = swim(&mux, kSwing, 100.0, 50);
  const JointVector before = mux.position();
  // A valid payload with a zero stamp, far behind the clock: refused as stamp_behind.
  Arrival junk = arrive(&mux, {0.1, 0.1, 0.1, 0.1}, 0.0, t + 0.005);
  EXPECT_EQ(junk.reason, RejectReason::kStampBehind);
  EXPECT_FALSE(junk.out);
  EXPECT_EQ(mux.position(), before);
  // Early in a simulation the clock is within max_stamp_lag of zero: the order refuses it then.
  ServoMux early(simConfig());
  const double t_early = swim(&early, kSwing, 0.1, 10);
  junk = arrive(&early, {0.1, 0.1, 0.1, 0.1}, 0.0, t_early + 0.005);
  EXPECT_EQ(junk.reason, RejectReason::kOutOfOrder);
  EXPECT_FALSE(junk.out);
  // Refused for its payload too (junk that says nothing valid): still no tick behind the last.
  junk = arrive(&early, {0.1, std::nan(""), 0.1, 0.1}, 0.0, t_early + 0.005);
  EXPECT_FALSE(junk.out);
  // The real stream goes on with one rate-limited step, no restart.
  const Arrival next = arrive(&mux, kSwing, t + kPeriod, t + kPeriod);
  ASSERT_TRUE(next.out);
  EXPECT_LE(maxStep(next.out->position, before), kSpeed * kPeriod + 1e-12);
  EXPECT_EQ(mux.counters().clock_jumps, 0u);
  EXPECT_EQ(mux.counters().rejects[0][static_cast<int>(RejectReason::kStampBehind)], 1u);
}

TEST(ServoMuxStamp, FarFutureStampIsRefusedSoTheRealStreamKeepsTicking) {
  ServoMux mux(simConfig());
  double t = swim(&mux, kSwing, 10.0, 50);
  const Arrival junk = arrive(&mux, {0.1, 0.1, 0.1, 0.1}, t + 100.0, t);
  EXPECT_EQ(junk.reason, RejectReason::kStampAhead);
  EXPECT_FALSE(junk.out);
  // Every real command after it ticks, each step within max_speed x period: no restart at the safe
  // pose (what ticking the mux 100 s ahead did: the next real command went "back in time").
  JointVector prev = mux.position();
  for (int k = 1; k <= 10; ++k) {
    const Arrival a = arrive(&mux, {-0.4, 0.4, -0.4, 0.4}, t + k * kPeriod, t + k * kPeriod);
    ASSERT_FALSE(a.reason);
    ASSERT_TRUE(a.out);
    EXPECT_LE(maxStep(a.out->position, prev), kSpeed * kPeriod + 1e-12);
    EXPECT_EQ(a.out->mode, MuxMode::kCpgOnly);
    prev = a.out->position;
  }
  EXPECT_EQ(mux.counters().clock_jumps, 0u);
  // Just inside the lead (the clock reaching the mux after the command of its tick) is accepted.
  t += 10 * kPeriod;
  EXPECT_FALSE(arrive(&mux, kSwing, t + kPeriod, t).reason);
}

TEST(ServoMuxStamp, ARealSimulatorResetIsToldByTheClockAndStartsOver) {
  ServoMux mux(simConfig());
  const double t = swim(&mux, kSwing, 50.0, 50);
  ASSERT_GT(mux.position().cwiseAbs().maxCoeff(), 0.3);
  // The simulator restarted: /clock, and its states' stamps, begin again near zero.
  const Arrival first = arrive(&mux, kSwing, 0.02, 0.02);
  EXPECT_EQ(mux.counters().clock_jumps, 1u);
  ASSERT_FALSE(first.reason);
  ASSERT_TRUE(first.out);
  EXPECT_TRUE(first.out->position.isZero());  // restarted at the safe pose (dt = 0 on the first tick)
  // From there the new time line swims normally.
  const Arrival second = arrive(&mux, kSwing, 0.04, 0.04);
  ASSERT_TRUE(second.out);
  EXPECT_NEAR(second.out->position[0], kSpeed * kPeriod, 1e-12);
  // An old-time-line command still in a queue is junk now: far ahead of the clock.
  EXPECT_EQ(arrive(&mux, kSwing, t + kPeriod, 0.04).reason, RejectReason::kStampAhead);
  // A junk stamp cannot fake a jump: only the clock can.
  arrive(&mux, kSwing, 0.0, 0.05);
  EXPECT_EQ(mux.counters().clock_jumps, 1u);
}

TEST(ServoMuxStamp, WithoutRestartAClockJumpKeepsTheOutput) {
  ServoMuxConfig c = simConfig();
  c.restart_on_clock_jump = false;
  ServoMux mux(c);
  swim(&mux, kSwing, 50.0, 50);
  const JointVector held = mux.position();
  const Arrival a = arrive(&mux, kSwing, 10.0, 10.0);
  EXPECT_EQ(mux.counters().clock_jumps, 1u);
  ASSERT_TRUE(a.out);
  EXPECT_EQ(a.out->position, held);  // dt = 0: not a step
}

TEST(ServoMuxStamp, ResendAtTheLastTickTicksAgainButNothingBehindIt) {
  ServoMux mux(simConfig());
  const double t = swim(&mux, kSwing, 1.0, 20);
  const JointVector at_t = mux.position();
  // A lockstep resend: the same stamp is answered again, with the same command.
  const Arrival resend = arrive(&mux, kSwing, t, t);
  EXPECT_FALSE(resend.reason);
  ASSERT_TRUE(resend.out);
  EXPECT_EQ(resend.out->position, at_t);
  // Junk with a bad payload, stamped a tick behind: the stamp is judged first, and no tick (it
  // would go back in time).
  const Arrival late = arrive(&mux, {0.1, 0.1, 0.1}, t - kPeriod, t);
  EXPECT_EQ(late.reason, RejectReason::kOutOfOrder);
  EXPECT_FALSE(late.out);
  // And ahead of the stream within the lead: it ticks from the last good command; the real command
  // behind that tick is taken (newer than the one held) without ticking back.
  const Arrival ahead = arrive(&mux, {0.1, 0.1, 0.1}, t + 2 * kPeriod, t);
  EXPECT_EQ(ahead.reason, RejectReason::kSizeMismatch);
  ASSERT_TRUE(ahead.out);
  const Arrival real = arrive(&mux, kSwing, t + kPeriod, t + kPeriod);
  EXPECT_FALSE(real.reason);
  EXPECT_FALSE(real.out);
  EXPECT_TRUE(arrive(&mux, kSwing, t + 3 * kPeriod, t + 3 * kPeriod).out);
  EXPECT_EQ(mux.counters().clock_jumps, 0u);
}

TEST(ServoMuxStamp, UnknownClockChecksOnlyTheOrder) {
  ServoMux mux(simConfig());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(arrive(&mux, kSwing, 5.0, nan).reason);  // no /clock yet: the stamp is all there is
  EXPECT_EQ(arrive(&mux, kSwing, 4.0, nan).reason, RejectReason::kOutOfOrder);
  EXPECT_EQ(arrive(&mux, kSwing, -1.0, nan).reason, RejectReason::kBadStamp);
  EXPECT_EQ(mux.counters().clock_jumps, 0u);
}

TEST(ServoMuxStamp, CompensationIsJudgedTheSameWay) {
  ServoMux mux(simConfig());
  EXPECT_EQ(mux.submit(InputSource::kCompensation, kNames, {0, 0, 0, 0}, 0.0, 30.0),
            RejectReason::kStampBehind);
  EXPECT_EQ(mux.submit(InputSource::kCompensation, kNames, {0, 0, 0, 0}, 130.0, 30.0),
            RejectReason::kStampAhead);
  EXPECT_FALSE(mux.submit(InputSource::kCompensation, kNames, {0, 0, 0, 0}, 30.0, 30.0));
  EXPECT_EQ(mux.submit(InputSource::kCompensation, kNames, {0, 0, 0, 0}, 29.98, 30.0),
            RejectReason::kOutOfOrder);
  EXPECT_TRUE(mux.hasCompensationFor(30.0));
  EXPECT_EQ(mux.counters().totalRejects(InputSource::kCompensation), 3u);
}

TEST(ServoMuxStamp, BadWindowsAreRefusedWithTheirName) {
  ServoMuxConfig c;
  c.max_stamp_lead = 0.0;
  EXPECT_NE(c.validate().find("max_stamp_lead"), std::string::npos);
  c = ServoMuxConfig{};
  c.max_stamp_lag = std::numeric_limits<double>::infinity();
  EXPECT_NE(c.validate().find("max_stamp_lag"), std::string::npos);
}

}  // namespace
}  // namespace asc_fish

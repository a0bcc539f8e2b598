// A lost CPG is a ramp, not a jump: ServoMux driven as the servo_mux node drives it (a tick per CPG
// command, and its own ticks from a timer at the control rate when the CPG falls silent), through
// every mode change: normal -> compensation lost (cpg_only) -> normal -> CPG lost (safe pose, then
// held) -> CPG back -> normal. Every command is within max_speed * period of the previous one on
// every joint, and commands keep coming while the CPG is dead.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "asc_fish/core/servo/servo_mux.h"

namespace asc_fish {
namespace {

const std::vector<std::string> kNames{"joint1", "joint2", "joint3", "joint4"};

struct Command {
  double stamp;
  JointVector q;
  MuxMode mode;
  bool own;
};

// The gait: a travelling wave near the servos' rated speed (0.6 rad at 1.5 Hz: 5.7 rad/s of 6).
JointVector gait(double t) {
  JointVector q;
  for (int j = 0; j < kNumJoints; ++j) q[j] = 0.6 * std::sin(2.0 * M_PI * 1.5 * t - 0.8 * j);
  return q;
}

std::vector<double> vec(const JointVector& q) { return {q[0], q[1], q[2], q[3]}; }

// The node's loop (src/ros/servo_mux_node.cpp, trigger cpg) on a simulated clock, event by event:
// the CPG publishes the command of each tick k * period, arriving `lag` later (it computes from the
// state; up to 15 ms, so that its command sometimes arrives after an own tick of later time); the
// compensator answers each tick after the CPG; the node's own-tick timer fires every period with
// jitter, out of phase with the CPG.
class NodeLoop {
 public:
  NodeLoop(const ServoMuxConfig& config, unsigned seed) : mux_(config), period_(config.period), rng_(seed) {}

  // Runs from the current time to `until` (s) with the CPG and the compensator alive or not.
  void run(double until, bool cpg_alive, bool comp_alive) {
    while (true) {
      const double cpg_arrival = next_tick_ + cpg_lag_;
      const double comp_arrival = cpg_arrival + 0.002;
      const double t = std::min({cpg_arrival, timer_});
      if (t >= until) break;
      if (timer_ <= cpg_arrival) {
        if (mux_.ownTickDue(timer_)) record(mux_.ownTick(timer_), timer_, true);
        timer_ += period_ + jitter(0.004);
        continue;
      }
      const double stamp = next_tick_;
      if (comp_alive && comp_arrival < until) {
        pending_comp_ = stamp;
      }
      if (cpg_alive) {
        ASSERT_FALSE(mux_.submitCpg(kNames, vec(gait(stamp)), stamp));
        if (mux_.triggerTickDue(stamp)) record(mux_.update(stamp), stamp, false);
      }
      // The compensation of this tick comes after its CPG command; the next tick uses it.
      if (pending_comp_ == stamp) {
        ASSERT_FALSE(mux_.submitCompensation(kNames, {0.03, -0.03, 0.02, -0.01}, stamp));
      }
      next_tick_ += period_;
      cpg_lag_ = 0.001 + jitter(0.014);
    }
  }

  const std::vector<Command>& commands() const { return commands_; }
  const ServoMux& mux() const { return mux_; }

 private:
  double jitter(double max) { return std::uniform_real_distribution<double>(0.0, max)(rng_); }
  void record(const MuxOutput& out, double stamp, bool own) { commands_.push_back({stamp, out.position, out.mode, own}); }

  ServoMux mux_;
  double period_;
  std::mt19937 rng_;
  double next_tick_ = 0.0;
  double cpg_lag_ = 0.002;
  double timer_ = 0.005;
  double pending_comp_ = -1.0;
  std::vector<Command> commands_;
};

std::vector<MuxMode> modeSequence(const std::vector<Command>& cmds) {
  std::vector<MuxMode> seq;
  for (const Command& c : cmds) {
    if (seq.empty() || seq.back() != c.mode) seq.push_back(c.mode);
  }
  return seq;
}

TEST(ServoMuxRamp, EveryModeChangeStepsAtMostMaxSpeedTimesPeriodAndCommandsKeepComing) {
  const ServoMuxConfig config;  // as config/servo_mux.yaml: 6 rad/s, 50 Hz, timeouts 0.1 s
  const double max_step = 6.0 * config.period;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    NodeLoop loop(config, seed);
    loop.run(1.0, true, true);    // normal
    loop.run(2.0, true, false);   // the compensator dies: the CPG alone
    loop.run(3.0, true, true);    // it is back
    const std::size_t before_loss = loop.commands().size();
    loop.run(5.0, false, true);   // the CPG dies: ramp to the safe pose, then hold it
    const std::size_t before_back = loop.commands().size();
    loop.run(7.0, true, true);    // the CPG is back: ramp back up to the gait
    const std::vector<Command>& cmds = loop.commands();
    ASSERT_GT(cmds.size(), 300u);

    // The first tick has no compensation yet (it answers each CPG command after it).
    EXPECT_EQ(modeSequence(cmds), (std::vector<MuxMode>{MuxMode::kCpgOnly, MuxMode::kNormal, MuxMode::kCpgOnly,
                                                        MuxMode::kNormal, MuxMode::kSafePose, MuxMode::kNormal}))
        << "seed " << seed;
    double worst = 0.0, longest_gap = 0.0;
    for (std::size_t k = 1; k < cmds.size(); ++k) {
      ASSERT_GT(cmds[k].stamp, cmds[k - 1].stamp) << "seed " << seed << " command " << k;
      worst = std::max(worst, (cmds[k].q - cmds[k - 1].q).cwiseAbs().maxCoeff());
      longest_gap = std::max(longest_gap, cmds[k].stamp - cmds[k - 1].stamp);
    }
    EXPECT_LE(worst, max_step + 1e-12) << "seed " << seed;
    // Silence is at most the CPG's timeout plus one timer period (and its jitter) at the loss.
    EXPECT_LE(longest_gap, config.cpg_timeout + config.period + 0.004 + 1e-9) << "seed " << seed;

    // While the CPG is dead: own ticks, once a period, the ramp taking as many steps as the
    // distance needs, then the safe pose held exactly.
    const JointVector at_loss = cmds[before_loss - 1].q;
    const int ramp_steps = static_cast<int>(std::ceil(at_loss.cwiseAbs().maxCoeff() / max_step - 1e-9));
    std::vector<Command> dead(cmds.begin() + before_loss, cmds.begin() + before_back);
    ASSERT_GT(dead.size(), 80u) << "seed " << seed;  // 2 s less the timeout, at 50 Hz: about 95
    int moving = 0;
    for (const Command& c : dead) {
      EXPECT_TRUE(c.own) << "seed " << seed;
      EXPECT_EQ(c.mode, MuxMode::kSafePose);
      if (!c.q.isZero(0.0)) ++moving;
    }
    EXPECT_GE(ramp_steps, 2) << "the gait was too close to the safe pose to show a ramp, seed " << seed;
    EXPECT_EQ(moving, ramp_steps - 1) << "seed " << seed;  // the last step lands on it
    for (std::size_t k = 1; k < dead.size(); ++k) {
      EXPECT_LE(dead[k].stamp - dead[k - 1].stamp, 1.5 * config.period + 0.004 + 1e-9) << "seed " << seed;
    }
    // Back: own ticks until its first command arrives, then only the CPG ticks (the handback goes
    // through a CPG tick), and the output reaches the gait plus the compensation.
    std::size_t first_cpg = before_back;
    while (first_cpg < cmds.size() && cmds[first_cpg].own) ++first_cpg;
    ASSERT_LT(first_cpg, cmds.size());
    for (std::size_t k = first_cpg; k < cmds.size(); ++k) EXPECT_FALSE(cmds[k].own) << "seed " << seed << " " << k;
    const JointVector expected = gait(cmds.back().stamp) + JointVector(0.03, -0.03, 0.02, -0.01);
    EXPECT_LT((cmds.back().q - expected).cwiseAbs().maxCoeff(), 1e-9) << "seed " << seed;
    EXPECT_EQ(loop.mux().counters().clock_jumps, 0u) << "seed " << seed;
  }
}

TEST(ServoMuxRamp, HoldActionKeepsPublishingTheHeldPose) {
  ServoMuxConfig config;
  config.cpg_timeout_action = ServoMuxConfig::TimeoutAction::kHold;
  NodeLoop loop(config, 3);
  loop.run(1.0, true, true);
  const std::size_t before_loss = loop.commands().size();
  loop.run(2.0, false, true);
  const std::vector<Command>& cmds = loop.commands();
  ASSERT_GT(cmds.size() - before_loss, 40u);
  for (std::size_t k = before_loss; k < cmds.size(); ++k) {
    EXPECT_EQ(cmds[k].mode, MuxMode::kHold);
    EXPECT_TRUE(cmds[k].q.isApprox(cmds[before_loss - 1].q, 0.0));
  }
}

TEST(ServoMuxRamp, OwnTicksComeOnlyAfterTheCpgTimeoutThenEveryPeriod) {
  ServoMuxConfig c;
  c.cpg_timeout = 0.125;  // times in 1/64 s below: exact in binary
  c.period = 1.0 / 32.0;
  ServoMux mux(c);
  EXPECT_FALSE(mux.ownTickDue(100.0));  // before the first tick: nothing to guard
  ASSERT_FALSE(mux.submitCpg(kNames, {0.3, 0.3, 0.3, 0.3}, 1.0));
  mux.update(1.0);
  EXPECT_FALSE(mux.ownTickDue(1.0));
  EXPECT_FALSE(mux.ownTickDue(1.125));  // exactly the timeout: the CPG may still be in time
  EXPECT_TRUE(mux.ownTickDue(1.126));
  EXPECT_FALSE(mux.ownTickDue(std::nan("")));
  EXPECT_EQ(mux.ownTick(1.15625).mode, MuxMode::kSafePose);
  EXPECT_TRUE(mux.ownTicking());
  EXPECT_FALSE(mux.ownTickDue(1.15625 + 0.4 * c.period));
  EXPECT_TRUE(mux.ownTickDue(1.15625 + 0.5 * c.period));
  mux.ownTick(1.1875);
  // The CPG is back with a command computed before that own tick: taken, but no tick at its stamp,
  // and, fresh, it stops the own ticks: its next command ticks.
  ASSERT_FALSE(mux.submitCpg(kNames, {0.3, 0.3, 0.3, 0.3}, 1.17));
  EXPECT_FALSE(mux.triggerTickDue(1.17));
  EXPECT_FALSE(mux.triggerTickDue(1.1875));
  EXPECT_FALSE(mux.ownTickDue(1.21875));
  EXPECT_TRUE(mux.triggerTickDue(1.19));
  ASSERT_FALSE(mux.submitCpg(kNames, {0.3, 0.3, 0.3, 0.3}, 1.19));
  EXPECT_EQ(mux.update(1.19).mode, MuxMode::kCpgOnly);
  EXPECT_FALSE(mux.ownTicking());
  EXPECT_FALSE(mux.ownTickDue(1.25));
  // After a CPG tick its own stamp ticks again (a lockstep resend), an earlier one does not: time
  // going back is for the clock to say (observeClock), never a command's stamp.
  EXPECT_TRUE(mux.triggerTickDue(1.19));
  EXPECT_FALSE(mux.triggerTickDue(1.0));
  // Lost again: own ticks after the timeout.
  EXPECT_TRUE(mux.ownTickDue(1.375));
  EXPECT_EQ(mux.counters().own_ticks, 2u);
  mux.reset(JointVector::Zero());
  EXPECT_FALSE(mux.ownTickDue(100.0));
}

TEST(ServoMuxRamp, AClockThatStandsStillBetweenTicksNeverGetsAnOwnTick) {
  // Lockstep simulation: sim time moves only when the mux's command for the tick has arrived, and
  // the node's timer sees the time of the last tick (or one tick later). Neither a live CPG, nor a
  // CPG whose commands are refused or stale, nor a dead one while time stands still, gives an own
  // tick: the commands the simulator gets are only the CPG's, so the episode stays deterministic.
  ServoMuxConfig c;
  ServoMux mux(c);
  double t = 0.0;
  for (int k = 0; k < 500; ++k, t += c.period) {
    // From tick 100 on, the CPG's commands are refused (a bad message) but their stamps tick.
    if (k < 100) {
      ASSERT_FALSE(mux.submitCpg(kNames, vec(gait(t)), t));
    } else {
      ASSERT_TRUE(mux.submitCpg(kNames, {0.1, std::nan("")}, t).has_value());
    }
    EXPECT_FALSE(mux.ownTickDue(t)) << k;
    mux.update(t);
    EXPECT_FALSE(mux.ownTickDue(t)) << k;
    EXPECT_FALSE(mux.ownTickDue(t + c.period)) << k;  // the simulator stepped: its new time
  }
  EXPECT_EQ(mux.mode(), MuxMode::kSafePose);  // the refused commands: the safe pose, by CPG ticks
  // The CPG dies: the simulator waits for a command of the next tick, time stays there.
  for (int k = 0; k < 100; ++k) EXPECT_FALSE(mux.ownTickDue(t));
  EXPECT_EQ(mux.counters().own_ticks, 0u);
}

}  // namespace
}  // namespace asc_fish

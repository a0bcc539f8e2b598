// Randomised abuse of ServoMux: malformed and extreme inputs, erratic clocks, e-stop toggling.
// Whatever comes in, every output must be finite, inside the joint limits, and within the rated-speed
// step of the previous output (max_speed * min(dt, max_dt, period), own ticks included); e-stop must
// always win; compensation must never add more than K_l.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <algorithm>

#include "asc_fish/core/servo/servo_mux.h"

namespace asc_fish {
namespace {

class Fuzzer {
 public:
  explicit Fuzzer(unsigned seed) : rng_(seed) {}

  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng_); }
  int pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng_); }

  // A value that is often plausible and often hostile.
  double wildValue() {
    static const double specials[] = {std::numeric_limits<double>::quiet_NaN(),
                                      std::numeric_limits<double>::infinity(),
                                      -std::numeric_limits<double>::infinity(),
                                      std::numeric_limits<double>::max(),
                                      -std::numeric_limits<double>::max(),
                                      std::numeric_limits<double>::denorm_min(),
                                      1e300, -1e300, 0.0, -0.0};
    switch (pick(4)) {
      case 0: return specials[pick(10)];
      case 1: return uniform(-1e6, 1e6);
      default: return uniform(-1.5, 1.5);
    }
  }

  std::vector<std::string> names() {
    std::vector<std::string> n{"joint1", "joint2", "joint3", "joint4"};
    std::shuffle(n.begin(), n.end(), rng_);
    switch (pick(8)) {
      case 0: n.pop_back(); break;                       // too short
      case 1: n.push_back("joint1"); break;              // too long / duplicate
      case 2: n[pick(4)] = "joint" + std::to_string(pick(9)); break;  // unknown or duplicate
      case 3: n[pick(4)] = ""; break;
      case 4: n.clear(); break;
      default: break;                                    // well formed
    }
    return n;
  }

  std::vector<double> positions(size_t n) {
    if (pick(10) == 0) n = static_cast<size_t>(pick(7));  // length unrelated to the names
    std::vector<double> p(n);
    const bool hostile = pick(3) == 0;
    for (auto& v : p) v = hostile ? wildValue() : uniform(-1.2, 1.2);
    return p;
  }

  double stamp(double now) {
    switch (pick(12)) {
      case 0: return std::numeric_limits<double>::quiet_NaN();
      case 1: return -uniform(0.0, 10.0);
      case 2: return now + uniform(-5.0, 5.0);
      case 3: return 1e18;
      default: return now + uniform(-0.02, 0.0);
    }
  }

  double nextTime(double now) {
    switch (pick(40)) {
      case 0: return std::numeric_limits<double>::quiet_NaN();
      case 1: return now - uniform(0.0, 3.0);  // backwards
      case 2: return now + uniform(0.1, 20.0);  // a long gap
      case 3: return now;                       // same instant again
      default: return now + uniform(0.001, 0.05);
    }
  }

  ServoMuxConfig config() {
    ServoMuxConfig c;
    for (int j = 0; j < kNumJoints; ++j) {
      const double lo = -uniform(0.05, kJointLimit);
      const double hi = uniform(0.05, kJointLimit);
      c.limits.lower[j] = lo;
      c.limits.upper[j] = hi;
      c.limits.max_speed[j] = uniform(0.5, 10.0);
      c.safe_pose[j] = uniform(lo, hi);
    }
    c.limits.max_dt = uniform(0.02, 0.2);
    c.period = uniform(0.005, 0.1);
    c.compensation_limit = uniform(0.0, 0.05);
    c.cpg_timeout = uniform(0.02, 0.5);
    c.compensation_timeout = uniform(0.02, 0.5);
    c.cpg_timeout_action =
        pick(2) ? ServoMuxConfig::TimeoutAction::kSafePose : ServoMuxConfig::TimeoutAction::kHold;
    return c;
  }

 private:
  std::mt19937_64 rng_;
};

TEST(ServoMuxFuzz, NoOutputEverLeavesLimitsExceedsRateOrIsNotFinite) {
  constexpr int kConfigs = 20;
  constexpr int kOpsPerConfig = 10000;
  Fuzzer f(20240611);
  long inputs = 0, rejected = 0, ticks = 0, own_ticks = 0;
  for (int k = 0; k < kConfigs; ++k) {
    const ServoMuxConfig c = f.config();
    ServoMux mux(c);
    JointVector prev = mux.position();
    double now = f.uniform(0.0, 100.0);
    double last_tick = std::numeric_limits<double>::quiet_NaN();
    JointVector cpg = JointVector::Zero();
    bool have_cpg = false;
    for (int op = 0; op < kOpsPerConfig; ++op) {
      const int what = f.pick(10);
      if (what <= 5) {
        const auto names = f.names();
        const auto pos = f.positions(names.size());
        const bool is_cpg = what <= 2;
        const auto reason = is_cpg ? mux.submitCpg(names, pos, f.stamp(now))
                                   : mux.submitCompensation(names, pos, f.stamp(now));
        ++inputs;
        if (reason) ++rejected;
        if (!reason && is_cpg) {
          for (size_t i = 0; i < names.size(); ++i) cpg[names[i].back() - '1'] = pos[i];
          have_cpg = true;
        }
        continue;
      }
      if (what == 6) {
        mux.setEstop(f.pick(3) == 0);
        continue;
      }
      const double t = f.nextTime(now);
      // Some ticks are the caller's own (as the node's timer makes them) when the mux says one is due.
      const bool own = f.pick(2) == 0 && mux.ownTickDue(t);
      if (own) ++own_ticks;
      const MuxOutput out = own ? mux.ownTick(t) : mux.update(t);
      ++ticks;
      // dt the limiter may use: time since the previous finite tick, 0 when going backwards.
      double dt = 0.0;
      if (std::isfinite(t)) {
        if (std::isfinite(last_tick) && t > last_tick) dt = t - last_tick;
        last_tick = t;
        now = t;
      }
      const double dt_used = std::min({dt, c.limits.max_dt, c.period});
      for (int j = 0; j < kNumJoints; ++j) {
        const double q = out.position[j];
        ASSERT_TRUE(std::isfinite(q)) << "config " << k << " op " << op;
        ASSERT_GE(q, c.limits.lower[j]) << "config " << k << " op " << op;
        ASSERT_LE(q, c.limits.upper[j]) << "config " << k << " op " << op;
        const double max_step = c.limits.max_speed[j] * dt_used;
        ASSERT_LE(std::abs(q - prev[j]), max_step + 1e-12)
            << "config " << k << " op " << op << " joint " << j << " dt " << dt;
        if (out.mode == MuxMode::kNormal || out.mode == MuxMode::kCpgOnly) {
          ASSERT_TRUE(have_cpg);
          // Either the rate limit binds, or the output is the CPG plus at most K_l, clamped.
          const bool limited = std::abs(std::abs(q - prev[j]) - max_step) < 1e-9;
          const double lo = std::clamp(cpg[j] - c.compensation_limit, c.limits.lower[j], c.limits.upper[j]);
          const double hi = std::clamp(cpg[j] + c.compensation_limit, c.limits.lower[j], c.limits.upper[j]);
          ASSERT_TRUE(limited || (q >= lo - 1e-12 && q <= hi + 1e-12))
              << "config " << k << " op " << op << " joint " << j << " q " << q << " cpg " << cpg[j];
        }
      }
      if (mux.estop() && std::isfinite(t)) {
        ASSERT_EQ(out.mode, MuxMode::kEstop);
      }
      prev = out.position;
    }
  }
  EXPECT_GE(inputs, 100000);
  // The generator must really produce both kinds, or the test proves little.
  EXPECT_GT(rejected, inputs / 5);
  EXPECT_LT(rejected, inputs * 9 / 10);
  EXPECT_GT(ticks, 50000);
  EXPECT_GT(own_ticks, 1000);
}

TEST(ServoMuxFuzz, RestartOnClockJumpLandsExactlyOnTheSafePose) {
  Fuzzer f(7);
  for (int k = 0; k < 200; ++k) {
    ServoMuxConfig c = f.config();
    c.restart_on_clock_jump = true;
    ServoMux mux(c);
    double now = 10.0;
    for (int i = 0; i < 50; ++i) {
      mux.submitCpg({"joint1", "joint2", "joint3", "joint4"},
                    {f.wildValue(), f.wildValue(), f.wildValue(), f.wildValue()}, now);
      mux.update(now);
      now += 0.02;
    }
    const MuxOutput out = mux.update(now - 5.0);
    ASSERT_TRUE(out.position.isApprox(c.safe_pose, 0.0) || (out.position - c.safe_pose).isZero());
  }
}

}  // namespace
}  // namespace asc_fish

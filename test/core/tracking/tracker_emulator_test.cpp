// TrackerEmulator: a real tracker's rate, noise, latency and dropouts, as the tank publishes them.
#include "asc_fish/core/tracking/tracker_emulator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace asc_fish {
namespace {

constexpr double kSimPeriod = 0.02;  // the simulator's control period

Pose2D truthAt(double t) { return {0.1 * t, 0.05 * t, 0.3}; }

// Feeds `seconds` of truth at 50 Hz, taking what is due at each truth time.
std::vector<StampedPose> run(TrackerEmulator* e, double seconds, std::vector<double>* released = nullptr) {
  std::vector<StampedPose> out;
  for (int k = 0; k * kSimPeriod <= seconds + 1e-9; ++k) {
    const double t = k * kSimPeriod;
    e->addTruth(t, truthAt(t));
    for (const StampedPose& p : e->takeDue(t)) {
      out.push_back(p);
      if (released) released->push_back(t);
    }
  }
  return out;
}

TEST(TrackerEmulator, SamplesAtItsRateStampedWhenTakenReleasedLate) {
  TrackerEmulatorOptions o;
  o.position_noise = o.heading_noise = o.dropout_probability = 0.0;
  o.marker = {-0.05, 0.0, 0.0};
  TrackerEmulator e(o);
  std::vector<double> released;
  const std::vector<StampedPose> s = run(&e, 2.0, &released);
  ASSERT_GE(s.size(), 49u);
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_NEAR(s[i].stamp, i * 0.04, 1e-9);  // every other 50 Hz state
    // Released at the first truth time at least `latency` after the stamp.
    EXPECT_GE(released[i] + 1e-9, s[i].stamp + o.latency);
    EXPECT_LT(released[i], s[i].stamp + o.latency + kSimPeriod);
    const Pose2D head = headPose(s[i].marker, o.marker);
    EXPECT_NEAR(head.x, truthAt(s[i].stamp).x, 1e-12);
    EXPECT_NEAR(s[i].marker.x, truthAt(s[i].stamp).x - 0.05 * std::cos(0.3), 1e-12);
  }
}

TEST(TrackerEmulator, NoiseHasTheAskedSpread) {
  TrackerEmulatorOptions o;
  o.dropout_probability = 0.0;
  o.latency = 0.0;
  TrackerEmulator e(o);
  const std::vector<StampedPose> s = run(&e, 400.0);
  double sx = 0.0, syaw = 0.0;
  for (const StampedPose& p : s) {
    const Pose2D t = truthAt(p.stamp);
    sx += (p.marker.x - t.x) * (p.marker.x - t.x);
    syaw += (p.marker.yaw - t.yaw) * (p.marker.yaw - t.yaw);
  }
  ASSERT_EQ(s.size(), 10001u);
  EXPECT_NEAR(std::sqrt(sx / s.size()), 0.003, 0.0002);
  EXPECT_NEAR(std::sqrt(syaw / s.size()), 0.02, 0.001);
}

TEST(TrackerEmulator, DropoutsLoseBurstsOfSamples) {
  TrackerEmulatorOptions o;
  o.dropout_probability = 0.05;
  o.dropout_burst = 0.2;
  TrackerEmulator e(o);
  const std::vector<StampedPose> s = run(&e, 200.0);
  EXPECT_LE(s.size(), e.taken());  // all released but the last, still within its latency
  EXPECT_GE(s.size() + 1, e.taken());
  EXPECT_EQ(e.taken() + e.dropped(), 5001u);
  // A dropout loses its own sample and those of the next 0.2 s (4 more at 25 Hz): gaps of 0.24 s.
  int bursts = 0;
  for (std::size_t i = 1; i < s.size(); ++i) {
    const double gap = s[i].stamp - s[i - 1].stamp;
    if (gap > 0.05) {
      ++bursts;
      EXPECT_GE(gap, 0.24 - 1e-9);
    }
  }
  EXPECT_GT(bursts, 80);  // about 5000 / (1/0.05 + 5) = 200 bursts, fewer when they overlap
  const double lost = static_cast<double>(e.dropped()) / (e.taken() + e.dropped());
  EXPECT_GT(lost, 0.15);
  EXPECT_LT(lost, 0.25);
}

TEST(TrackerEmulator, SeededAndRestartedByTimeGoingBack) {
  TrackerEmulator a, b;
  const std::vector<StampedPose> sa = run(&a, 5.0), sb = run(&b, 5.0);
  ASSERT_EQ(sa.size(), sb.size());
  for (std::size_t i = 0; i < sa.size(); ++i) EXPECT_EQ(sa[i].marker.x, sb[i].marker.x);
  TrackerEmulatorOptions o;
  o.seed = 2;
  TrackerEmulator c(o);
  EXPECT_NE(run(&c, 5.0)[0].marker.x, sa[0].marker.x);
  // A simulator reset: sampling restarts at the new time 0, nothing stale is released.
  a.addTruth(0.0, truthAt(0.0));
  const std::vector<StampedPose> after = a.takeDue(10.0);
  EXPECT_LE(after.size(), 1u);
  for (const StampedPose& p : after) EXPECT_EQ(p.stamp, 0.0);
}

TEST(TrackerEmulator, OptionsOutOfRangeNamed) {
  TrackerEmulatorOptions o;
  o.rate = 0.0;
  EXPECT_THROW(TrackerEmulator{o}, std::invalid_argument);
  o = TrackerEmulatorOptions();
  o.dropout_probability = 1.0;
  try {
    TrackerEmulator e(o);
    ADD_FAILURE();
  } catch (const std::invalid_argument& err) {
    EXPECT_NE(std::string(err.what()).find("dropout_probability"), std::string::npos);
  }
}

}  // namespace
}  // namespace asc_fish

// PowerMeter: the rail energy over an interval from stamped (voltage, current) samples: the exact
// integral of the piecewise linear power they define, interpolated at the interval's bounds, in
// any arrival order; no sample, a stale meter, a gap and a refused sample each say why.
#include "asc_fish/core/episode/power_meter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace asc_fish;

namespace {
constexpr std::int64_t kMs = 1000000;  // ns
constexpr std::int64_t kS = 1000 * kMs;
constexpr std::int64_t kT0 = 100 * kS;  // stamps far from 0, as ROS times are
}  // namespace

TEST(PowerMeter, IntegratesAPiecewiseLinearPowerExactly) {
  PowerMeter m(0.1);
  // 6 V rail; power 6 W, 12 W, 0 W, 6 W at 0, 10, 20, 30 ms.
  ASSERT_EQ(m.add(kT0, 6.0, 1.0), "");
  ASSERT_EQ(m.add(kT0 + 10 * kMs, 6.0, 2.0), "");
  ASSERT_EQ(m.add(kT0 + 20 * kMs, 6.0, 0.0), "");
  ASSERT_EQ(m.add(kT0 + 30 * kMs, 6.0, 1.0), "");
  // Trapezoids: 0.01 * (9 + 6 + 3) = 0.18 J.
  const PowerMeter::Energy e = m.energy(kT0, kT0 + 30 * kMs);
  ASSERT_TRUE(e.known) << e.why;
  EXPECT_NEAR(e.joules, 0.18, 1e-12);
  // Adjacent intervals add up to the whole.
  const double a = m.energy(kT0, kT0 + 13 * kMs).joules, b = m.energy(kT0 + 13 * kMs, kT0 + 30 * kMs).joules;
  EXPECT_NEAR(a + b, 0.18, 1e-12);
  EXPECT_DOUBLE_EQ(m.energy(kT0 + 5 * kMs, kT0 + 5 * kMs).joules, 0.0);
}

TEST(PowerMeter, InterpolatesThePowerAtTheIntervalsBounds) {
  PowerMeter m(0.1);
  m.add(kT0, 2.0, 0.0);             // 0 W
  m.add(kT0 + 20 * kMs, 2.0, 10.0);  // 20 W: the power ramps at 1 W/ms
  // [5, 15] ms: power 5 -> 15 W, mean 10 W over 10 ms = 0.1 J.
  const PowerMeter::Energy e = m.energy(kT0 + 5 * kMs, kT0 + 15 * kMs);
  ASSERT_TRUE(e.known) << e.why;
  EXPECT_NEAR(e.joules, 0.1, 1e-12);
  // Past the newest sample, within the timeout, its power is held: 20 W for 50 ms.
  EXPECT_NEAR(m.energy(kT0 + 20 * kMs, kT0 + 70 * kMs).joules, 1.0, 1e-12);
  // Before the oldest, likewise its power: 0 W.
  EXPECT_NEAR(m.energy(kT0 - 50 * kMs, kT0).joules, 0.0, 1e-12);
}

TEST(PowerMeter, SamplesOutOfOrderGiveTheSameEnergy) {
  PowerMeter in_order(0.1), shuffled(0.1);
  const double currents[] = {1.0, 3.0, 0.5, 2.0, 2.5};
  for (int i = 0; i < 5; ++i) in_order.add(kT0 + i * 10 * kMs, 6.0, currents[i]);
  for (int i : {3, 0, 4, 2, 1}) shuffled.add(kT0 + i * 10 * kMs, 6.0, currents[i]);
  const auto a = in_order.energy(kT0 + 3 * kMs, kT0 + 37 * kMs), b = shuffled.energy(kT0 + 3 * kMs, kT0 + 37 * kMs);
  ASSERT_TRUE(a.known && b.known);
  EXPECT_DOUBLE_EQ(a.joules, b.joules);
  EXPECT_GT(a.joules, 0.0);
}

TEST(PowerMeter, NoSampleYetIsNamedNotZero) {
  const PowerMeter m(0.1);
  const PowerMeter::Energy e = m.energy(kT0, kT0 + 20 * kMs);
  EXPECT_FALSE(e.known);
  EXPECT_NE(e.why.find("no sample"), std::string::npos) << e.why;
}

TEST(PowerMeter, AMeterThatStoppedIsStale) {
  PowerMeter m(0.1);
  for (int i = 0; i <= 10; ++i) m.add(kT0 + i * 10 * kMs, 6.0, 1.0);  // until 100 ms, then nothing
  EXPECT_TRUE(m.energy(kT0 + 180 * kMs, kT0 + 200 * kMs).known);       // the newest 100 ms old: held
  const PowerMeter::Energy e = m.energy(kT0 + 200 * kMs, kT0 + 220 * kMs);
  EXPECT_FALSE(e.known);
  EXPECT_NE(e.why.find("stale"), std::string::npos) << e.why;
  // A meter that starts late does not answer for the time before it either.
  EXPECT_FALSE(m.energy(kT0 - 300 * kMs, kT0 - 280 * kMs).known);
}

TEST(PowerMeter, AGapBetweenSamplesIsNamed) {
  PowerMeter m(0.05);
  m.add(kT0, 6.0, 1.0);
  m.add(kT0 + 200 * kMs, 6.0, 1.0);  // 200 ms without a sample, the timeout 50 ms
  const PowerMeter::Energy e = m.energy(kT0 + 90 * kMs, kT0 + 110 * kMs);
  EXPECT_FALSE(e.known);
  EXPECT_NE(e.why.find("gap"), std::string::npos) << e.why;
}

TEST(PowerMeter, RefusesNanInfAndNegativeVoltageAndTheirIntervals) {
  PowerMeter m(0.1);
  for (int i = 0; i <= 4; ++i) m.add(kT0 + i * 10 * kMs, 6.0, 1.0);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  EXPECT_NE(m.add(kT0 + 45 * kMs, nan, 1.0).find("voltage"), std::string::npos);
  EXPECT_NE(m.add(kT0 + 55 * kMs, -6.0, 1.0).find("negative"), std::string::npos);
  EXPECT_NE(m.add(kT0 + 65 * kMs, 6.0, inf).find("current"), std::string::npos);
  EXPECT_NE(m.add(0, 6.0, 1.0).find("stamp"), std::string::npos);
  for (int i = 5; i <= 9; ++i) m.add(kT0 + i * 10 * kMs, 6.0, 1.0);
  // Intervals away from the refused samples are known; those that hold one are not, naming it.
  EXPECT_TRUE(m.energy(kT0, kT0 + 40 * kMs).known);
  EXPECT_TRUE(m.energy(kT0 + 70 * kMs, kT0 + 90 * kMs).known);
  const PowerMeter::Energy e = m.energy(kT0 + 40 * kMs, kT0 + 60 * kMs);
  EXPECT_FALSE(e.known);
  EXPECT_NE(e.why.find("refused"), std::string::npos) << e.why;
  EXPECT_NE(e.why.find("voltage"), std::string::npos) << e.why;
  // Zero volts is a rail that is off, not garbage: 0 W. A negative current is a back-driven servo.
  EXPECT_EQ(m.add(kT0 + 100 * kMs, 0.0, 1.0), "");
  EXPECT_EQ(m.add(kT0 + 110 * kMs, 6.0, -0.5), "");
}

TEST(PowerMeter, ForgetBeforeKeepsWhatLaterIntervalsNeed) {
  PowerMeter m(0.1);
  for (int i = 0; i <= 10; ++i) m.add(kT0 + i * 10 * kMs, 6.0, i);
  const double before = m.energy(kT0 + 35 * kMs, kT0 + 80 * kMs).joules;
  m.forgetBefore(kT0 + 35 * kMs);
  EXPECT_EQ(m.size(), 8u);  // 30 ms .. 100 ms
  EXPECT_DOUBLE_EQ(m.energy(kT0 + 35 * kMs, kT0 + 80 * kMs).joules, before);
  EXPECT_THROW(PowerMeter(0.0), std::invalid_argument);
}

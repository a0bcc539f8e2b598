// PowerMeterEmulation: samples at its own rate whose current times the rail voltage is the servo
// power averaged over the sample period (so the samples' energy is the simulator's), with seeded
// Gaussian noise of the given std; bad configurations are refused.
#include "asc_fish/core/sim/power_meter_emulation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

using namespace asc_fish;

namespace {
// 20 ms steps whose power alternates 10 W and 30 W: the energy after step k.
double energyAfter(int k) { return 0.02 * (20.0 * k + (k % 2 == 1 ? -10.0 : 0.0)); }

std::vector<PowerMeterEmulation::Sample> run(const PowerMeterEmulation::Config& c, int steps) {
  PowerMeterEmulation m(c);
  std::vector<PowerMeterEmulation::Sample> out;
  for (int k = 0; k <= steps; ++k) m.advance(1.0 + 0.02 * k, energyAfter(k), &out);
  return out;
}
}  // namespace

TEST(PowerMeterEmulation, EachSampleIsTheMeanPowerOverItsPeriod) {
  PowerMeterEmulation::Config c;
  c.rate = 100.0;
  c.voltage = 5.0;
  const auto s = run(c, 10);  // 0.2 s: 20 samples of 10 ms
  ASSERT_EQ(s.size(), 20u);
  double energy = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_NEAR(s[i].time, 1.0 + 0.01 * static_cast<double>(i + 1), 1e-12);
    EXPECT_EQ(s[i].voltage, 5.0);
    // Steps 1, 3, ... at 10 W, 2, 4, ... at 30 W; two samples per step.
    EXPECT_NEAR(s[i].voltage * s[i].current, (i / 2) % 2 == 0 ? 10.0 : 30.0, 1e-9) << i;
    energy += s[i].voltage * s[i].current * 0.01;
  }
  EXPECT_NEAR(energy, energyAfter(10), 1e-12);
}

TEST(PowerMeterEmulation, ASlowMeterAveragesOverSteps) {
  PowerMeterEmulation::Config c;
  c.rate = 25.0;  // 40 ms: one 10 W and one 30 W step per sample
  const auto s = run(c, 10);
  ASSERT_EQ(s.size(), 5u);
  for (const auto& x : s) EXPECT_NEAR(x.voltage * x.current, 20.0, 1e-9);
}

TEST(PowerMeterEmulation, TheNoiseHasTheGivenStdAndTheSeedRepeatsIt) {
  PowerMeterEmulation::Config c;
  c.rate = 500.0;
  c.voltage = 6.0;
  c.noise = 0.05;
  c.seed = 7;
  const auto a = run(c, 1000), b = run(c, 1000);  // 20 s, 10000 samples
  ASSERT_EQ(a.size(), b.size());
  double sum = 0.0, sum2 = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].current, b[i].current);
    const double clean = ((i / 10) % 2 == 0 ? 10.0 : 30.0) / 6.0;
    sum += a[i].current - clean;
    sum2 += (a[i].current - clean) * (a[i].current - clean);
  }
  const double n = static_cast<double>(a.size()), mean = sum / n;
  EXPECT_NEAR(mean, 0.0, 0.005);
  EXPECT_NEAR(std::sqrt(sum2 / n - mean * mean), 0.05, 0.003);
}

TEST(PowerMeterEmulation, RefusesABadConfiguration) {
  PowerMeterEmulation::Config c;
  c.rate = 0.0;
  EXPECT_THROW(PowerMeterEmulation{c}, std::invalid_argument);
  c = PowerMeterEmulation::Config{};
  c.voltage = -6.0;
  EXPECT_THROW(PowerMeterEmulation{c}, std::invalid_argument);
  c = PowerMeterEmulation::Config{};
  c.noise = std::nan("");
  EXPECT_THROW(PowerMeterEmulation{c}, std::invalid_argument);
}

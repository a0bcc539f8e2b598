// HopfCpg and CpgParams: the output has the commanded rhythm, stays continuous when parameters change,
// all 16 parameters act on it, and bad parameters are refused with their name and value.
#include "asc_fish/core/cpg/hopf_cpg.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <vector>

namespace asc_fish {
namespace {

using ::testing::HasSubstr;
constexpr double kPi = 3.14159265358979323846;

double wrapPi(double a) { return std::remainder(a, 2.0 * kPi); }

CpgParams gait() {
  CpgParams p;
  p.amplitude << 0.15, 0.25, 0.35, 0.5;
  p.frequency = JointVector::Constant(1.3);
  p.phase << 0.4, 0.8, -0.5, 1.0;
  p.offset << 0.05, -0.1, 0.2, -0.25;
  return p;
}

// Samples the output of `cpg` for `duration` s at `dt`; row k is the output after k+1 steps.
std::vector<JointVector> run(HopfCpg& cpg, double duration, double dt) {
  std::vector<JointVector> out;
  const int n = static_cast<int>(std::lround(duration / dt));
  for (int k = 0; k < n; ++k) out.push_back(cpg.step(dt));
  return out;
}

struct Rhythm {
  double frequency, amplitude, offset;
  std::vector<double> upCrossings;  // times the signal crosses its centre line upwards
};

Rhythm measure(const std::vector<JointVector>& q, int joint, double t0, double dt) {
  Rhythm m{};
  double lo = 1e9, hi = -1e9;
  for (const auto& v : q) {
    lo = std::min(lo, v(joint));
    hi = std::max(hi, v(joint));
  }
  m.amplitude = 0.5 * (hi - lo);
  m.offset = 0.5 * (hi + lo);
  for (std::size_t k = 1; k < q.size(); ++k) {
    const double a = q[k - 1](joint) - m.offset, b = q[k](joint) - m.offset;
    if (a < 0.0 && b >= 0.0) m.upCrossings.push_back(t0 + dt * (k - 1 + a / (a - b)));
  }
  const auto& c = m.upCrossings;
  m.frequency = c.size() >= 2 ? (c.size() - 1) / (c.back() - c.front()) : 0.0;
  return m;
}

TEST(HopfCpg, OutputHasCommandedFrequencyAmplitudeOffsetAndLags) {
  const CpgParams p = gait();
  HopfCpg cpg(p);
  cpg.reset();  // from rest: it must get there by itself
  const double dt = 0.002;
  run(cpg, 6.0, dt);  // settle
  const auto q = run(cpg, 6.0, dt);
  std::vector<Rhythm> m;
  for (int j = 0; j < kNumJoints; ++j) m.push_back(measure(q, j, 0.0, dt));
  for (int j = 0; j < kNumJoints; ++j) {
    SCOPED_TRACE(j);
    EXPECT_NEAR(m[j].frequency, 1.3, 1e-3);
    EXPECT_NEAR(m[j].amplitude, p.amplitude(j), 2e-3);
    EXPECT_NEAR(m[j].offset, p.offset(j), 2e-3);
  }
  for (int j = 1; j < kNumJoints; ++j) {
    SCOPED_TRACE(j);
    // joint j lags joint j-1 by phase(j): it crosses later by phase(j) / (2 pi f).
    const double lagTime = m[j].upCrossings[2] - m[j - 1].upCrossings[2];
    const double lag = wrapPi(2.0 * kPi * 1.3 * lagTime);
    EXPECT_NEAR(lag, p.phase(j), 0.01);
  }
}

TEST(HopfCpg, JointOnePhaseIsAgainstTheClock) {
  CpgParams p = gait();
  p.phase(0) = 1.0;
  HopfCpg cpg(p);
  cpg.resetOnCycle();
  // Joint 1 follows offset + A cos(2 pi f t + phase(0)).
  const double dt = 0.001;
  for (int k = 1; k <= 4000; ++k) {
    const JointVector q = cpg.step(dt);
    const double t = k * dt;
    ASSERT_NEAR(q(0), p.offset(0) + p.amplitude(0) * std::cos(2 * kPi * 1.3 * t + 1.0), 1e-6)
        << "t = " << t;
  }
}

TEST(HopfCpg, StartsAtRestAndRampsUpWithinAFewCycles) {
  HopfCpg cpg(gait());
  const JointVector q0 = cpg.step(0.02);
  EXPECT_LT(q0.cwiseAbs().maxCoeff(), 0.05);  // no jump at the start of an episode
  run(cpg, 3.0, 0.02);                        // < 4 cycles at 1.3 Hz
  for (int j = 0; j < kNumJoints; ++j) EXPECT_NEAR(cpg.radius()(j), gait().amplitude(j), 0.01 * 0.5);
}

TEST(HopfCpg, ContinuousAcrossParameterChangeAndConvergesToNewGait) {
  const double dt = 0.005;
  HopfCpg cpg(gait());
  cpg.resetOnCycle();
  run(cpg, 2.0, dt);
  CpgParams next;
  next.amplitude << 0.5, 0.1, 0.45, 0.3;
  next.frequency = JointVector::Constant(2.0);
  next.phase << -2.0, -0.7, 1.5, 0.3;
  next.offset << -0.2, 0.2, -0.1, 0.25;
  JointVector before = cpg.output();
  cpg.setParams(next);
  EXPECT_EQ(cpg.output(), before) << "setParams must not move the output";
  // The largest speed of the output is bounded by the new and old rhythms plus the convergence
  // dynamics; a jump would show as one step far above it.
  double maxStep = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const JointVector q = cpg.step(dt);
    maxStep = std::max(maxStep, (q - before).cwiseAbs().maxCoeff());
    before = q;
  }
  const double rhythmSlope = 2 * kPi * 2.0 * 0.5 * dt;  // max |d/dt A cos| * dt at the new gait
  EXPECT_LT(maxStep, 2.0 * rhythmSlope);
  EXPECT_GT(maxStep, 0.5 * rhythmSlope);

  // Convergence "within a few cycles": restart the clock on the new gait and compare a run of the
  // changed CPG, from 4 cycles (2 s) after the change, against a CPG that started on it.
  HopfCpg changed(gait());
  changed.resetOnCycle();
  run(changed, 2.0, dt);
  changed.setParams(next);
  run(changed, 2.0, dt);
  const auto a = run(changed, 2.0, dt);
  for (int j = 0; j < kNumJoints; ++j) {
    const Rhythm m = measure(a, j, 0.0, dt);
    EXPECT_NEAR(m.amplitude, next.amplitude(j), 0.01);
    EXPECT_NEAR(m.offset, next.offset(j), 0.01);
    EXPECT_NEAR(m.frequency, 2.0, 0.01);
  }
  for (int j = 1; j < kNumJoints; ++j) {
    EXPECT_NEAR(wrapPi(changed.phase()(j - 1) - changed.phase()(j)), next.phase(j), 0.02) << j;
  }
}

TEST(HopfCpg, TimeStepDoesNotChangeTheTrajectory) {
  HopfCpg a(gait()), b(gait());
  for (int k = 0; k < 500; ++k) {
    const JointVector qa = a.step(0.02);
    b.step(0.005);
    b.step(0.005);
    const JointVector qb = b.step(0.01);
    ASSERT_LT((qa - qb).cwiseAbs().maxCoeff(), 1e-6) << "step " << k;
  }
}

TEST(HopfCpg, EveryOneOfTheSixteenParametersActsOnTheOutput) {
  const CpgParams base = gait();
  HopfCpg ref(base);
  const auto q0 = run(ref, 5.0, 0.02);
  for (int i = 0; i < kNumCpgParams; ++i) {
    CpgVector v = base.toVector();
    v(i) += (i / kNumJoints == CpgParams::kFrequency) ? 0.1 : 0.05;
    HopfCpg cpg(CpgParams::fromVector(v));
    const auto q = run(cpg, 5.0, 0.02);
    double diff = 0.0;
    for (std::size_t k = 0; k < q.size(); ++k) diff = std::max(diff, (q[k] - q0[k]).cwiseAbs().maxCoeff());
    EXPECT_GT(diff, 0.01) << CpgParams::name(i);
  }
}

TEST(HopfCpg, SmallFrequencyMismatchLocksAtACommonFrequency) {
  CpgParams p = gait();
  p.frequency << 1.2, 1.3, 1.4, 1.35;
  HopfCpg cpg(p);
  cpg.resetOnCycle();
  const double dt = 0.002;
  run(cpg, 10.0, dt);
  const auto q = run(cpg, 8.0, dt);
  const double f0 = measure(q, 0, 0.0, dt).frequency;
  EXPECT_GT(f0, 1.2);
  EXPECT_LT(f0, 1.4);
  for (int j = 1; j < kNumJoints; ++j) EXPECT_NEAR(measure(q, j, 0.0, dt).frequency, f0, 2e-3);
}

TEST(HopfCpg, OutputStaysInsideJointLimitsAtTheBoxCorners) {
  CpgParams p;
  p.amplitude = JointVector::Constant(0.6);
  p.offset << 0.27, -0.27, 0.27, -0.27;
  p.frequency = JointVector::Constant(3.0);
  p.phase = JointVector::Constant(kPi);
  HopfCpg cpg(p);
  for (const auto& q : run(cpg, 10.0, 0.02)) ASSERT_LE(q.cwiseAbs().maxCoeff(), kJointLimit);
}

TEST(HopfCpg, ZeroAmplitudeDecaysSmoothlyAndCanGrowBack) {
  CpgParams p = gait();
  HopfCpg cpg(p);
  cpg.resetOnCycle();
  p.amplitude.setZero();
  cpg.setParams(p);
  run(cpg, 5.0, 0.02);
  EXPECT_LT(cpg.radius().maxCoeff(), 0.03);
  p.amplitude = gait().amplitude;
  cpg.setParams(p);
  run(cpg, 5.0, 0.02);
  for (int j = 0; j < kNumJoints; ++j) EXPECT_NEAR(cpg.radius()(j), p.amplitude(j), 0.01);
}

TEST(HopfCpg, RefusesBadTimeStep) {
  HopfCpg cpg(gait());
  EXPECT_THROW(cpg.step(0.0), std::invalid_argument);
  EXPECT_THROW(cpg.step(-0.01), std::invalid_argument);
  EXPECT_THROW(cpg.step(std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
}

TEST(CpgParams, VectorOrderAndRoundTrip) {
  const CpgParams p = gait();
  const CpgVector v = p.toVector();
  EXPECT_EQ(v(0), 0.15);   // amplitude joint1
  EXPECT_EQ(v(5), 1.3);    // frequency joint2
  EXPECT_EQ(v(11), 1.0);   // phase joint4
  EXPECT_EQ(v(12), 0.05);  // offset joint1
  EXPECT_EQ(CpgParams::fromVector(v), p);
  EXPECT_EQ(CpgParams::name(6), "frequency[2] (joint3)");
}

TEST(CpgParams, RefusesOutOfBoundsAndNonFiniteNamingTheParameter) {
  CpgParams p = gait();
  p.amplitude(1) = 0.7;
  try {
    p.validate();
    FAIL() << "accepted amplitude 0.7";
  } catch (const CpgParamError& e) {
    EXPECT_THAT(e.what(), HasSubstr("amplitude[1] (joint2)"));
    EXPECT_THAT(e.what(), HasSubstr("0.7"));
  }
  p = gait();
  p.frequency(3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(p.validate(), CpgParamError);
  p = gait();
  p.frequency(0) = 0.1;
  EXPECT_THROW(p.validate(), CpgParamError);
  p = gait();
  p.offset(2) = -0.3;
  EXPECT_THROW(p.validate(), CpgParamError);
  p = gait();
  p.phase(0) = 3.5;
  EXPECT_THROW(p.validate(), CpgParamError);
  EXPECT_THROW(HopfCpg{p}, CpgParamError);
  HopfCpg cpg(gait());
  EXPECT_THROW(cpg.setParams(p), CpgParamError);
  EXPECT_EQ(cpg.params(), gait()) << "a refused set must leave the parameters unchanged";
  EXPECT_THROW(CpgParams::fromVector(Eigen::VectorXd::Zero(15)), CpgParamError);
  // The box guarantees the joint limits.
  const CpgVector& hi = CpgParams::upperBounds();
  EXPECT_LT(hi(0) + hi(12), kJointLimit);
}

class CpgYaml : public ::testing::Test {
 protected:
  std::string path_ = ::testing::TempDir() + "cpg_params_test.yaml";
  void write(const std::string& text) { std::ofstream(path_) << text; }
  void TearDown() override { std::remove(path_.c_str()); }
  std::string error() {
    try {
      loadCpgParams(path_);
    } catch (const CpgParamError& e) {
      return e.what();
    }
    return "(accepted)";
  }
};

TEST_F(CpgYaml, SaveLoadRoundTripIsExact) {
  CpgParams p = gait();
  p.phase(2) = 0.1 + 0.2;  // not representable in few digits
  saveCpgParams(path_, p, "test");
  EXPECT_EQ(loadCpgParams(path_), p);
  std::ifstream tmp(path_ + ".tmp");
  EXPECT_FALSE(tmp.good()) << "temporary file left behind";
}

TEST_F(CpgYaml, ErrorsNameTheKey) {
  write("amplitude: [0.1, 0.1, 0.1, 0.1]\nfrequency: [1, 1, 1, 1]\nphase: [0, 0, 0, 0]\n");
  EXPECT_THAT(error(), HasSubstr("'offset'"));
  write("amplitude: [0.1, 0.1, 0.1]\nfrequency: [1, 1, 1, 1]\nphase: [0, 0, 0, 0]\noffset: [0,0,0,0]\n");
  EXPECT_THAT(error(), HasSubstr("'amplitude'"));
  write("amplitude: [0.1, 0.1, 0.1, 0.1]\nfrequency: [1, x, 1, 1]\nphase: [0, 0, 0, 0]\noffset: [0,0,0,0]\n");
  EXPECT_THAT(error(), HasSubstr("frequency[1]"));
  write("amplitude: [0.1, 0.1, 0.1, 0.1]\nfrequency: [1, 1, 1, 9]\nphase: [0, 0, 0, 0]\noffset: [0,0,0,0]\n");
  EXPECT_THAT(error(), HasSubstr("frequency[3] (joint4) = 9"));
  write("amplitude: [0.1, 0.1, 0.1, 0.1]\nfrequency: [1, 1, 1, .nan]\nphase: [0, 0, 0, 0]\noffset: [0,0,0,0]\n");
  EXPECT_THAT(error(), HasSubstr("not finite"));
  EXPECT_THAT(error(), HasSubstr(path_));
}

TEST_F(CpgYaml, ShippedHandGaitLoads) {
  const CpgParams p = loadCpgParams(std::string(ASC_FISH_SOURCE_DIR) + "/config/cpg_hand_gait.yaml");
  EXPECT_GT(p.amplitude(3), 0.0);
}

}  // namespace
}  // namespace asc_fish

namespace asc_fish {
namespace {

TEST(CpgParams, PerturbedScalesByHalfRangeAndStaysInTheBox) {
  CpgParams base = gait();
  CpgVector eps = CpgVector::Zero();
  eps(4) = 1.0;    // frequency joint1: half range 1.4 Hz
  eps(0) = 100.0;  // amplitude joint1: far past the bound
  const CpgParams p = CpgParams::perturbed(base, eps, 0.1);
  EXPECT_NEAR(p.frequency(0), 1.3 + 0.14, 1e-12);
  EXPECT_EQ(p.amplitude(0), 0.6);
  EXPECT_EQ(p.phase, base.phase);
  EXPECT_THROW(CpgParams::perturbed(base, eps, -0.1), CpgParamError);
  eps(3) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(CpgParams::perturbed(base, eps, 0.1), CpgParamError);
}

}  // namespace
}  // namespace asc_fish

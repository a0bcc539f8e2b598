// System identification, a small version of the proof in docs/system_identification.md: a hidden
// fish (the shipped model with three parameters changed) is recorded on two short gaits, the
// shipped model is fitted to them, and the fit must recover the hidden values and predict a third,
// unseen gait. Then the same with tracker outliers injected, and the refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "asc_fish/core/sim/fish_sim.h"
#include "asc_fish/core/sim/sim_recording.h"
#include "asc_fish/core/sysid/synthetic_fish.h"
#include "asc_fish/core/sysid/system_identification.h"

using namespace asc_fish;

namespace {

constexpr double kSeconds = 5.0;

struct Fixture {
  FishSim nominal{defaultModelPath()};
  WorldParams start = worldParamsOf(*nominal.model());
  WorldParams truth = start;
  FishSim hidden{nominal};
  std::vector<FreeParameter> free;

  Fixture() {
    truth.body_fluid[3] *= 0.8;  // Kutta lift of the body
    truth.fin_fluid[0] *= 1.25;  // blunt drag of the fin
    truth.kp *= 0.875;
    applyWorldParams(truth, *nominal.model(), hidden.mutableModel());
    free = parseFreeParameters({"body.kutta_lift", "fin.blunt_drag", "kp"}, start);
  }
  std::vector<Recording> record(bool outliers) {
    std::vector<Recording> out;
    for (const NamedGait& g : fitGaits()) {
      Recording r = simulateRecording(&hidden, g.gait, kSeconds, g.name);
      if (outliers) {
        // Half-metre tracker jumps on 3 % of the samples, a few of them in a row.
        for (std::size_t i = 7; i < r.poses.size(); i += 33) {
          r.poses[i].pose.x += 0.5;
          if (i % 2) r.poses[i + 1].pose.y -= 0.5;
        }
      }
      CleaningReport report;
      out.push_back(cleanRecording(r, {}, &report));
      if (outliers) {
        EXPECT_GT(report.pose_outliers, 0);
      }
    }
    return out;
  }
  FitOptions options() const {
    FitOptions o;
    o.free = free;
    o.max_evaluations = 150;
    return o;
  }
  double unseenVelocityError(const WorldParams& p) {
    const NamedGait g = unseenGait();
    SystemIdentifier check(nominal, {cleanRecording(simulateRecording(&hidden, g.gait, kSeconds, g.name), {}, nullptr)});
    std::vector<TrajectoryErrorSummary> s;
    check.residuals(p, ErrorScales{}, &s);
    return s[0].mean_velocity_error;
  }
};

void expectRecovered(const FitResult& r, const WorldParams& truth, double tolerance) {
  for (const ParameterEstimate& p : r.parameters) {
    const double t = worldParam(truth, p.key);
    EXPECT_NEAR(p.fitted / t, 1.0, tolerance) << p.key << ": fitted " << p.fitted << ", truth " << t;
  }
}

// parseFreeParameters' refusal of specs, "" when it accepts them.
std::string refusalOf(const std::vector<std::string>& specs, const WorldParams& start) {
  try {
    parseFreeParameters(specs, start);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(SystemIdentification, RecoversTheHiddenFishAndPredictsAnUnseenGait) {
  Fixture f;
  SystemIdentifier id(f.nominal, f.record(false), 2);
  const FitResult r = id.fit(f.start, f.options());
  ASSERT_EQ(r.parameters.size(), 3u);
  expectRecovered(r, f.truth, 0.05);
  EXPECT_LT(r.cost_fitted, 0.01 * r.cost_start);
  EXPECT_LT(r.error_fitted.mean_velocity_error, r.error_start.mean_velocity_error);
  // All three are identifiable from two gaits: the weakest direction is well above the cut.
  ASSERT_EQ(r.combinations.size(), 3u);
  for (const auto& c : r.combinations) EXPECT_TRUE(c.identifiable) << c.sensitivity;
  const double before = f.unseenVelocityError(f.start), after = f.unseenVelocityError(r.fitted);
  EXPECT_LE(after, 0.01);
  EXPECT_LT(after, 0.5 * before);
  const std::string report = formatFitReport(r);
  EXPECT_NE(report.find("fin.blunt_drag"), std::string::npos);
  EXPECT_NE(report.find("identifiable"), std::string::npos);
}

TEST(SystemIdentification, TrackerOutliersDoNotSpoilTheFit) {
  Fixture f;
  SystemIdentifier id(f.nominal, f.record(true), 2);
  const FitResult r = id.fit(f.start, f.options());
  expectRecovered(r, f.truth, 0.05);
}

TEST(SystemIdentification, FindsTheCommandDelay) {
  Fixture f;
  FitOptions o = f.options();
  o.free = parseFreeParameters({"kp"}, f.start);
  o.delays = {0, 1, 2, 3};
  f.truth = f.start;
  f.truth.kp *= 0.875;
  applyWorldParams(f.truth, *f.nominal.model(), f.hidden.mutableModel());
  std::vector<Recording> recs;
  for (const NamedGait& g : fitGaits()) {
    recs.push_back(cleanRecording(simulateRecording(&f.hidden, g.gait, 3.0, g.name, 2), {}, nullptr));
  }
  SystemIdentifier id(f.nominal, recs, 2);
  const FitResult r = id.fit(f.start, o);
  EXPECT_EQ(r.fitted.command_delay_ticks, 2);
  EXPECT_NEAR(r.fitted.kp, f.truth.kp, 0.02 * f.truth.kp);
}

TEST(SystemIdentification, RefusesBadFreeParametersNamingThem) {
  const WorldParams start;
  auto message = [&](const std::vector<std::string>& specs) { return refusalOf(specs, start); };
  EXPECT_NE(message({"fin.kutta"}).find("'fin.kutta'"), std::string::npos);
  // Magnus lift is off (0) in the shipped model: a relative fit cannot start there.
  EXPECT_NE(message({"body.magnus_lift"}).find("body.magnus_lift"), std::string::npos);
  EXPECT_NE(message({"kp:5:8"}).find("kp:5:8"), std::string::npos);
  EXPECT_NE(message({"kp:x:8"}).find("not numbers"), std::string::npos);
  EXPECT_EQ(message({"kp:2:8", "fin.blunt_drag"}), "");
  EXPECT_THROW(SystemIdentifier(FishSim(defaultModelPath()), {}), std::invalid_argument);
  FitOptions o;
  o.horizons = {5.0, 3.0};
  try {
    o.validate();
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("horizons"), std::string::npos) << e.what();
  }
  o = FitOptions{};
  o.delays = {-1};
  EXPECT_THROW(o.validate(), std::invalid_argument);
}

// A servo whose zero is off is seen only through the body's motion (the joint states of a fish behind
// a servo board are its targets): the fit finds joint1's 0.05 rad from the tracked poses alone.
TEST(SystemIdentification, RecoversAServosZeroFromTheBodysMotion) {
  Fixture f;
  f.truth = f.start;
  f.truth.servo_zero[0] = 0.05;
  f.truth.fin_fluid[0] *= 1.25;
  applyWorldParams(f.truth, *f.nominal.model(), f.hidden.mutableModel());
  FitOptions o = f.options();
  // Joint1's zero alone: with all four free, 5 s recordings pin down the zeros' weighted sum (the
  // net bend that turns the fish) but hardly how it is shared (docs/system_identification.md).
  o.free = parseFreeParameters({"fin.blunt_drag", "zero_joint1"}, f.start);
  SystemIdentifier id(f.nominal, f.record(false), 2);
  const FitResult r = id.fit(f.start, o);
  ASSERT_EQ(r.parameters.size(), 2u);
  EXPECT_EQ(r.parameters[1].key, "zero_joint1");
  EXPECT_NEAR(r.fitted.servo_zero[0], 0.05, 0.005);
  EXPECT_NEAR(r.fitted.fin_fluid[0], f.truth.fin_fluid[0], 0.05 * f.truth.fin_fluid[0]);
  EXPECT_LT(r.cost_fitted, 0.01 * r.cost_start);
  const std::string report = formatFitReport(r);
  EXPECT_NE(report.find("| +0.0500 |"), std::string::npos) << report;  // a zero's change is in rad, not %
  for (const auto& c : r.combinations) EXPECT_TRUE(c.identifiable) << report;
}

TEST(SystemIdentification, RefusesBadServoParametersNamingThem) {
  const WorldParams start;
  auto message = [&](const std::vector<std::string>& specs) { return refusalOf(specs, start); };
  // A zero starts at 0 and may go negative: it is fitted as an absolute change.
  EXPECT_EQ(message({"zero_joint1", "zero_joint4:-0.1:0.1", "gain_joint2"}), "");
  EXPECT_NE(message({"zero_joint5"}).find("'zero_joint5'"), std::string::npos);
  EXPECT_NE(message({"zero_joint1:0.01:0.1"}).find("zero_joint1:0.01:0.1"), std::string::npos);
  EXPECT_NE(message({"zero_joint2:-0.5:0.1"}).find("zero_joint2 must be within +-0.3"), std::string::npos)
      << message({"zero_joint2:-0.5:0.1"});
  EXPECT_NE(message({"gain_joint3:0.2:1.2"}).find("gain_joint3 must be within [0.5, 1.5]"), std::string::npos)
      << message({"gain_joint3:0.2:1.2"});
  const std::vector<FreeParameter> zeros = servoZeroFreeParameters(start);
  ASSERT_EQ(zeros.size(), 4u);
  EXPECT_EQ(zeros[3].key, "zero_joint4");
  EXPECT_DOUBLE_EQ(zeros[3].lower, -kServoZeroSpan);
  EXPECT_DOUBLE_EQ(zeros[3].upper, kServoZeroSpan);
  // Fit coordinates: 0.01 rad of a zero is one ln(1.1), as 10 % of a relative parameter.
  EXPECT_NEAR(fitCoordinate("zero_joint1", 0.0, 0.01), std::log(1.1), 1e-12);
  EXPECT_NEAR(fromFitCoordinate("zero_joint1", 0.02, std::log(1.1)), 0.03, 1e-12);
  EXPECT_NEAR(fitCoordinate("kp", 4.0, 4.4), std::log(1.1), 1e-12);
}

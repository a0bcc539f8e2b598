// BearingFamily: the mirror of a gait, the blend by bearing, and a family run through Rollout.
#include "asc_fish/core/cpg/bearing_family.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <limits>

#include "asc_fish/core/cpg/hopf_cpg.h"
#include "asc_fish/core/episode/rollout.h"

namespace asc_fish {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

const std::string kConfig = std::string(ASC_FISH_SOURCE_DIR) + "/config/";

CpgParams straightGait() { return loadCpgParams(kConfig + "cpg_hand_gait.yaml"); }

CpgParams leftGait() {
  CpgParams p = straightGait();
  p.offset = JointVector::Constant(-0.1);
  p.frequency = JointVector::Constant(1.3);
  return p;
}

BearingFamily family() { return twoSetFamily(straightGait(), leftGait(), 0.5); }

TEST(BearingFamily, MirrorIsTheNegatedSwingOfTheSameWave) {
  // In steady swimming the mirrored gait's command is the gait's own, negated, half a period later.
  CpgParams p = leftGait();
  HopfCpg a(p), b(mirroredCpg(p));
  a.resetOnCycle();
  b.resetOnCycle();
  const double half = 0.5 / 1.3;
  for (int k = 0; k < 500; ++k) a.step(0.002);
  for (int k = 0; k < 500; ++k) b.step(0.002);
  HopfCpg a2 = a;
  const int whole = static_cast<int>(half / 0.002);
  for (int k = 0; k < whole; ++k) a2.step(0.002);
  a2.step(half - whole * 0.002);
  EXPECT_LT((a2.output() + b.output()).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_EQ(mirroredCpg(mirroredCpg(p)).toVector(), p.toVector());
}

TEST(BearingFamily, BlendsByBearing) {
  const BearingFamily f = family();
  EXPECT_EQ(f.at(0.0).toVector(), straightGait().toVector());
  EXPECT_EQ(f.at(1.0).toVector(), leftGait().toVector());  // beyond the saturation: the turn alone
  EXPECT_EQ(f.at(-2.0).toVector(), mirroredCpg(leftGait()).toVector());
  const CpgParams half = f.at(0.25);
  EXPECT_NEAR(half.offset(0), -0.05, 1e-12);
  EXPECT_NEAR(half.frequency(0), 1.2, 1e-12);
  // The straight set is not mirrored: the blend is continuous through bearing 0.
  EXPECT_NEAR((f.at(-1e-9).toVector() - f.at(1e-9).toVector()).norm(), 0.0, 1e-6);
  EXPECT_NEAR(f.at(-0.25).offset(0), 0.05, 1e-12);
  EXPECT_THROW(twoSetFamily(straightGait(), leftGait(), 0.0), std::invalid_argument);
}

TEST(BearingFamily, InterpolatesBetweenNeighbouringSets) {
  BearingFamily f = family();
  CpgParams hard = leftGait();
  hard.offset = JointVector::Constant(-0.2);
  f.sets.push_back({1.5, hard});
  f.validate();
  EXPECT_NEAR(f.at(0.5).offset(0), -0.1, 1e-12);   // set 1 alone at its bearing
  EXPECT_NEAR(f.at(1.0).offset(0), -0.15, 1e-12);  // half way from set 1 to set 2
  EXPECT_NEAR(f.at(3.0).offset(0), -0.2, 1e-12);   // beyond the last: the last alone
  EXPECT_NEAR(f.at(-1.0).offset(0), 0.15, 1e-12);  // the right side mirrored
}

TEST(BearingFamily, BadFamiliesAreRefusedNamingTheSet) {
  const auto refused = [](BearingFamily f, const std::string& what) {
    EXPECT_THAT([&] { f.validate(); }, ThrowsMessage<std::invalid_argument>(HasSubstr(what)));
  };
  refused(BearingFamily{}, "no sets");
  BearingFamily f = family();
  f.sets[0].bearing = 0.1;
  refused(f, "sets[0].bearing");
  f = family();
  f.sets[1].bearing = std::nan("");
  refused(f, "sets[1].bearing = nan is not finite");
  f = family();
  f.sets.push_back({0.2, leftGait()});
  refused(f, "sets[2].bearing");
  f = family();
  f.sets[1].params.offset(2) = std::numeric_limits<double>::infinity();
  refused(f, "sets[1]");
}

TEST(BearingFamily, FileRoundTripsAndBadFilesAreRefusedNamingTheKey) {
  BearingFamily f = family();
  f.sets[1].has_target = true;
  f.sets[1].trained_for = Eigen::Vector2d(1.5, 1.5);
  const BearingFamily back = bearingFamilyFromYaml(YAML::Load(bearingFamilyToYaml(f, "a test")), "here");
  ASSERT_EQ(back.sets.size(), 2u);
  EXPECT_NEAR(back.sets[1].bearing, 0.5, 1e-10);
  EXPECT_EQ(back.sets[1].params.toVector(), leftGait().toVector());
  EXPECT_TRUE(back.sets[1].has_target);
  EXPECT_EQ(back.sets[1].trained_for, Eigen::Vector2d(1.5, 1.5));
  EXPECT_FALSE(back.sets[0].has_target);
  const auto refused = [](const std::string& text, const std::string& what) {
    EXPECT_THAT([&] { bearingFamilyFromYaml(YAML::Load(text), "fam.yaml"); },
                ThrowsMessage<std::invalid_argument>(HasSubstr(what)))
        << text;
  };
  const std::string cpg = "cpg: {amplitude: [0.1, 0.1, 0.1, 0.1], frequency: [1, 1, 1, 1], phase: [0, 0, 0, 0], "
                          "offset: [0, 0, 0, 0]}";
  refused("sets: []", "fam.yaml: 'sets' must be a non-empty list");
  refused("other: 1", "fam.yaml: unknown key 'other'");
  refused("sets: [{bearing_deg: .nan, " + cpg + "}]", "fam.yaml: sets[0].bearing_deg is not finite");
  refused("sets: [{" + cpg + "}]", "sets[0].bearing_deg is missing");
  refused("sets: [{bearing_deg: 0}]", "sets[0].cpg is missing");
  refused("sets: [{bearing_deg: 0, seed: 1, " + cpg + "}]", "unknown key 'sets[0].seed'");
  std::string bad = cpg;
  bad.replace(bad.find("frequency: [1"), 14, "frequency: [.inf");
  refused("sets: [{bearing_deg: 0, " + bad + "}]", "sets[0].cpg");
  refused("sets: [{bearing_deg: 0, trained_for: [1], " + cpg + "}]", "sets[0].trained_for");
  refused("sets: [{bearing_deg: 0, " + cpg + "}, {bearing_deg: 0, " + cpg + "}]", "sets[1].bearing");
}

TEST(BearingFamily, RolloutFollowsTheBearing) {
  FishSim sim(defaultModelPath());
  TaskSpec task = loadTaskSpec(kConfig + "task1.yaml");
  task.targets = {Eigen::Vector2d(0.0, 1.5)};  // to the left
  task.time_limit = 20.0;
  Rollout r(sim, task);
  const BearingFamily f = family();
  // A hook that always returns the starting parameters is the same episode as no hook.
  Rollout::Options same;
  const CpgParams straight = straightGait();
  same.cpg_params = [&](const FishState&, const Eigen::Vector2d&) { return std::optional<CpgParams>(straight); };
  EXPECT_EQ(r.run(straight, same).metrics.energy_j, r.run(straight).metrics.energy_j);
  Rollout::Options o;
  double min_y = 0.0;
  o.cpg_params = [&](const FishState& s, const Eigen::Vector2d&) -> std::optional<CpgParams> {
    min_y = std::min(min_y, s.pose.y);
    return f.at(std::atan2(1.5 - s.pose.y, -s.pose.x) - s.pose.yaw);
  };
  const EpisodeMetrics m = r.run(straight, o).metrics;
  EXPECT_LT(m.deviation_pct, r.run(straight).metrics.deviation_pct);  // it turns towards the target
}

}  // namespace
}  // namespace asc_fish

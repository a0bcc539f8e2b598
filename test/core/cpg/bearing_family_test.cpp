// BearingFamily: the mirror of a gait, the blend by bearing, and a family run through Rollout.
#include "asc_fish/core/cpg/bearing_family.h"

#include <gtest/gtest.h>

#include "asc_fish/core/cpg/hopf_cpg.h"
#include "asc_fish/core/episode/rollout.h"

namespace asc_fish {
namespace {

const std::string kConfig = std::string(ASC_FISH_SOURCE_DIR) + "/config/";

BearingFamily family() {
  BearingFamily f;
  f.straight = loadCpgParams(kConfig + "cpg_hand_gait.yaml");
  f.left = f.straight;
  f.left.offset = JointVector::Constant(-0.1);
  f.left.frequency = JointVector::Constant(1.3);
  return f;
}

TEST(BearingFamily, MirrorIsTheNegatedSwingOfTheSameWave) {
  // In steady swimming the mirrored gait's command is the gait's own, negated, half a period later.
  CpgParams p = family().left;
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
  EXPECT_EQ(f.at(0.0).toVector(), f.straight.toVector());
  EXPECT_EQ(f.at(1.0).toVector(), f.left.toVector());  // beyond the saturation: the turn alone
  EXPECT_EQ(f.at(-2.0).toVector(), mirroredCpg(f.left).toVector());
  const CpgParams half = f.at(f.saturation / 2);
  EXPECT_NEAR(half.offset(0), -0.05, 1e-12);
  EXPECT_NEAR(half.frequency(0), 1.2, 1e-12);
  BearingFamily bad = f;
  bad.saturation = 0.0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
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
  same.cpg_params = [&](const FishState&, const Eigen::Vector2d&) { return std::optional<CpgParams>(f.straight); };
  EXPECT_EQ(r.run(f.straight, same).metrics.energy_j, r.run(f.straight).metrics.energy_j);
  Rollout::Options o;
  double min_y = 0.0;
  o.cpg_params = [&](const FishState& s, const Eigen::Vector2d&) -> std::optional<CpgParams> {
    min_y = std::min(min_y, s.pose.y);
    return f.at(std::atan2(1.5 - s.pose.y, -s.pose.x) - s.pose.yaw);
  };
  const EpisodeMetrics m = r.run(f.straight, o).metrics;
  EXPECT_LT(m.deviation_pct, r.run(f.straight).metrics.deviation_pct);  // it turns towards the target
}

}  // namespace
}  // namespace asc_fish

// TrackedView and the episodes steered on it (Rollout::Options::tracking, TrainConfig::tracker): the
// controller sees the tank tracker's estimate (late and noisy), the task and the metrics the truth.
#include "asc_fish/core/tracking/tracked_view.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "asc_fish/core/episode/rollout.h"
#include "asc_fish/core/training/asc_trainer.h"
#include "support/test_files.h"
#include "support/training_fixture.h"

namespace asc_fish {
namespace {

FishState moving(double t, double speed) {
  FishState s;
  s.time = t;
  s.pose = Pose2D{speed * t, 0.0, 0.0};
  s.vx_world = s.v_forward = speed;
  s.q << 0.1, 0.2, 0.3, 0.4;
  return s;
}

TEST(TrackedView, SeesTheTruthUntilTheTrackerHasTheFishThenItsLateEstimate) {
  TrackedView view{EpisodeTracking{}};
  const FishState first = moving(0.0, 0.2);
  const FishState seen0 = view.see(first);
  EXPECT_FALSE(view.newest());
  EXPECT_EQ(seen0.pose.x, first.pose.x);
  // Swimming at 0.2 m/s for 2 s: the estimate is of a pose about 0.03 s (latency) + 0.08 s (the
  // estimator's delay) + up to a 25 Hz period old, so it is 2-4 cm behind; the joints are the truth's.
  FishState s, seen;
  for (int k = 1; k <= 100; ++k) {
    s = moving(0.02 * k, 0.2);
    seen = view.see(s);
  }
  ASSERT_TRUE(view.newest());
  const double lag = s.pose.x - seen.pose.x;
  EXPECT_GT(lag, 0.015) << lag;
  EXPECT_LT(lag, 0.045) << lag;
  EXPECT_NEAR(seen.vx_world, 0.2, 0.05);
  EXPECT_EQ(seen.q, s.q);
  EXPECT_EQ(seen.time, s.time);
}

TEST(TrackedView, SettledOnARestingFishItHasItAtTheStart) {
  TrackedView view{EpisodeTracking{}};
  FishState rest;
  rest.pose = Pose2D{1.0, -0.5, 0.3};
  view.settle(rest, 1.0);
  ASSERT_TRUE(view.newest());
  const FishState seen = view.see(rest);
  EXPECT_NEAR(seen.pose.x, 1.0, 0.01);
  EXPECT_NEAR(seen.pose.y, -0.5, 0.01);
  EXPECT_NEAR(seen.pose.yaw, 0.3, 0.06);
}

// Task 1's hand gait with the heading law steered on the tracker's view: the same seed, the same
// episode; another seed, another; the truth's metrics (no tracking) untouched.
TEST(TrackedView, AnEpisodeSteeredOnItIsItsSeedsAndNotTheTruths) {
  const FishSim sim(defaultModelPath());
  const TaskSpec task = shortTask1(0.4, 4.0);
  const CpgParams gait = handGaitParams();
  const auto run = [&](const EpisodeTracking* tracking) {
    Rollout rollout(sim, task);
    Rollout::Options o;
    o.tracking = tracking;
    // A course law on the seen heading (what the compensator's prior does): the offsets follow it.
    o.cpg_params = [&](const FishState& s, const Eigen::Vector2d& target) {
      CpgParams p = gait;
      const double bearing = std::atan2(target.y() - s.pose.y, target.x() - s.pose.x);
      const double e = std::remainder(bearing - s.pose.yaw, 2.0 * M_PI);
      for (int j = 0; j < kNumJoints; ++j) p.offset(j) = std::clamp(-0.5 * e, -0.2, 0.2);
      return std::optional<CpgParams>(p);
    };
    return rollout.run(gait, o).metrics;
  };
  const EpisodeMetrics truth = run(nullptr);
  EpisodeTracking a, b;
  a.emulator.seed = 1;
  b.emulator.seed = 2;
  const EpisodeMetrics seen_a = run(&a), again = run(&a), seen_b = run(&b);
  EXPECT_EQ(seen_a.score, again.score);
  EXPECT_NE(seen_a.score, truth.score);
  EXPECT_NE(seen_a.score, seen_b.score);
  EXPECT_NE(seen_a.reason, DoneReason::kDiverged);
  EXPECT_GT(seen_a.progress_m, 0.5 * truth.progress_m) << seen_a.summary();
  EXPECT_EQ(run(nullptr).score, truth.score);
}

TEST(TrackedView, TheTrainKeyIsReadAndInTheFingerprintOnlyWhenSet) {
  EXPECT_TRUE(trainConfigFromYaml(YAML::Load("{tracker: true}"), "test").tracker);
  EXPECT_FALSE(trainConfigFromYaml(YAML::Load("{rounds: 1}"), "test").tracker);
  EXPECT_FALSE(trainConfigToYaml(TrainConfig{})["tracker"]) << "an earlier run's fingerprint changed";
  TrainConfig c;
  c.tracker = true;
  EXPECT_TRUE(trainConfigToYaml(c)["tracker"].as<bool>());
  try {
    trainConfigFromYaml(YAML::Load("{tracker: sometimes}"), "test");
    ADD_FAILURE() << "tracker: sometimes was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("tracker"), std::string::npos) << e.what();
  }
}

// A training with tracker: true differs from the same training without, and is the same run again
// (its draws follow from the seed and the episode count).
TEST(TrackedView, ATrainingOnTheTrackersViewIsItsOwnAndRepeatable) {
  const FishSim sim(defaultModelPath());
  const auto train = [&](bool tracker, const std::string& name) {
    TrainConfig c = tinyTrainConfig();
    c.tracker = tracker;
    const std::string dir = freshTestDir("tracked_view_" + name);
    AscTrainer t(sim, shortTask1(0.4, 4.0), c, handGaitParams(), dir);
    EXPECT_TRUE(t.run());
    return slurp(dir + "/episodes.csv");
  };
  const std::string plain = train(false, "plain"), tracked = train(true, "tracked"), again = train(true, "again");
  EXPECT_NE(plain, tracked);
  EXPECT_EQ(tracked, again);
}

}  // namespace
}  // namespace asc_fish

// PathTrainer: a segment per waypoint, each trained from where the previous one reached its
// waypoint; the folder a path controller is loaded from.
#include "asc_fish/core/training/path_trainer.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "asc_fish/core/episode/path.h"
#include "support/test_files.h"
#include "support/training_fixture.h"

using namespace asc_fish;
namespace fs = std::filesystem;

namespace {

TaskSpec straightPath() {
  TaskSpec t = loadTaskSpec(std::string(ASC_FISH_SOURCE_DIR) + "/config/task1.yaml");
  t.name = "straight";
  t.targets = {{0.6, 0.0}, {1.2, 0.0}};
  t.reach_radius = 0.15;
  t.time_limit = 8.0;
  return t;
}

// Per process: two builds' test runs at once must not share a folder.
std::string tempDir(const std::string& name) {
  return freshTestDir("asc_fish_path_trainer_" + name + "_" + std::to_string(::getpid()));
}

TEST(PathTrainer, TrainsASegmentPerWaypointFromTheHandOver) {
  FishSim sim(defaultModelPath());
  const std::string dir = tempDir("two");
  PathTrainer trainer(sim, straightPath(), tinyTrainConfig(), handGaitParams(), dir);
  const PathTrainResult r = trainer.run();
  ASSERT_TRUE(r.complete);
  EXPECT_TRUE(r.run.success);
  EXPECT_EQ(r.run.reached, 2);
  EXPECT_EQ(r.episodes, 2 * plannedEpisodes(buildSchedule(tinyTrainConfig())));
  for (const char* f : {"path.yaml", "segments.yaml", "summary.json", "trajectory.csv", "segment_0/summary.json",
                        "segment_1/summary.json", "segment_1/cpg_params.yaml"}) {
    EXPECT_TRUE(fs::exists(fs::path(dir) / f)) << f;
  }
  // Segment 1 starts where segment 0's controller reached waypoint 0: within its reach radius,
  // heading wherever the fish was heading.
  const TaskSpec s1 = loadTaskSpec(dir + "/segment_1/task.yaml");
  EXPECT_EQ(s1.name, "straight_segment1");
  EXPECT_LE((Eigen::Vector2d(s1.start.x, s1.start.y) - Eigen::Vector2d(0.6, 0.0)).norm(), 0.15 + 1e-9);
  EXPECT_GT(s1.start.x, 0.3);
  const PathController c = loadPathController(dir);
  ASSERT_EQ(c.segments.size(), 2u);
  EXPECT_EQ(c.segments[1].waypoint, Eigen::Vector2d(1.2, 0.0));
  EXPECT_EQ(c.segments[1].params.toVector(), loadCpgParams(dir + "/segment_1/cpg_params.yaml").toVector());
  double d = 0;
  EXPECT_EQ(nearestSegment(c, Eigen::Vector2d(1.19, 0.01), &d), 1);
  EXPECT_LT(d, 0.02);

  // Run again: every segment is finished, nothing is trained again, the same path run.
  PathTrainer again(sim, straightPath(), tinyTrainConfig(), handGaitParams(), dir);
  const PathTrainResult r2 = again.run();
  EXPECT_TRUE(r2.complete);
  EXPECT_EQ(r2.run.energy_j, r.run.energy_j);
  fs::remove_all(dir);
}

TEST(PathTrainer, RefusesNegativeRetries) {
  FishSim sim(defaultModelPath());
  EXPECT_THROW(PathTrainer(sim, straightPath(), tinyTrainConfig(), handGaitParams(), "/tmp/asc_fish_path_trainer_never_made", -1),
               std::invalid_argument);
}

TEST(PathTrainer, RefusesABadPathNamingIt) {
  FishSim sim(defaultModelPath());
  TaskSpec p = straightPath();
  p.targets.push_back({0.62, 0.05});
  try {
    PathTrainer t(sim, p, tinyTrainConfig(), handGaitParams(), tempDir("bad"));
    FAIL() << "a duplicate waypoint was accepted";
  } catch (const TaskError& e) {
    EXPECT_NE(std::string(e.what()).find("waypoint 2 (0.62, 0.05) duplicates waypoint 0"), std::string::npos) << e.what();
  }
}

TEST(PathTrainer, ASegmentThatMissesItsWaypointIsNamed) {
  FishSim sim(defaultModelPath());
  TaskSpec p = straightPath();
  p.targets = {{0.6, 0.0}, {0.6, 1.0}};  // a right-angle turn the tiny budget cannot learn
  const std::string dir = tempDir("miss");
  PathTrainer t(sim, p, tinyTrainConfig(), handGaitParams(), dir, 1);  // one retry
  try {
    t.run();
    FAIL() << "the missed waypoint was not reported";
  } catch (const PathTrainingError& e) {
    // Retried once (another seed) before the path stops; both attempts' misses are named.
    const std::string what = e.what();
    EXPECT_NE(what.find("segment 1 does not reach waypoint 1 in any of 2 attempts"), std::string::npos) << what;
    EXPECT_NE(what.find(dir + "/segment_1: "), std::string::npos) << what;
    EXPECT_NE(what.find(dir + "/segment_1_retry1: "), std::string::npos) << what;
  }
  EXPECT_TRUE(fs::exists(dir + "/segment_1_retry1/summary.json"));
  EXPECT_FALSE(fs::exists(dir + "/segment_0_retry1"));  // segment 0 reached at the first attempt
  EXPECT_TRUE(fs::exists(dir + "/summary.json"));
  EXPECT_FALSE(fs::exists(dir + "/segments.yaml"));
  fs::remove_all(dir);
}

TEST(PathController, ASegmentFolderWithoutASummaryIsRefusedNamingIt) {
  // Without summary.json nothing says whether policy.bin is part of the segment's controller.
  const std::string dir = tempDir("no_summary");
  fs::create_directories(dir);
  saveCpgParams(dir + "/cpg_params.yaml", handGaitParams());
  std::ofstream(dir + "/policy.bin") << "stale";
  try {
    segmentControllerFromResults(dir, {0.6, 0.0});
    FAIL() << "a folder without summary.json was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'" + dir + "' has no summary.json"), std::string::npos) << e.what();
  }
  std::ofstream(dir + "/summary.json") << "{\"final_uses_compensator\": false}";
  const SegmentController c = segmentControllerFromResults(dir, {0.6, 0.0});
  EXPECT_TRUE(c.policy_file.empty());
  EXPECT_EQ(c.params, handGaitParams());
  fs::remove_all(dir);
}

TEST(PathController, RefusesAFolderWithoutSegments) {
  try {
    loadPathController(fs::temp_directory_path().string());
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("has no segments.yaml"), std::string::npos);
  }
}

}  // namespace

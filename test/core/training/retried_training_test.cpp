// trainWithRetries: a training whose best controller misses is trained again with another seed in
// a folder of its own; a resumed run checks the finished attempts again instead of training them.
#include "asc_fish/core/training/retried_training.h"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>

#include <gtest/gtest.h>

#include "support/test_files.h"
#include "support/training_fixture.h"

using namespace asc_fish;
namespace fs = std::filesystem;

namespace {

std::uint64_t attemptRunSeed(const std::string& dir) {
  return YAML::LoadFile(dir + "/checkpoint/state.yaml")["run"]["config"]["seed"].as<std::uint64_t>();
}

TEST(RetriedTraining, AMissIsTrainedAgainWithTheNextSeedInItsOwnFolder) {
  FishSim sim(defaultModelPath());
  const std::string dir = freshTestDir("asc_fish_retried_" + std::to_string(::getpid())) + "/set";
  const TaskSpec task = shortTask1(0.6, 8.0);
  TrainConfig config = tinyTrainConfig();
  config.setSeed(5);
  std::vector<std::string> checked;
  // The first attempt is declared a miss, the second reaches.
  const AttemptCheckFn check = [&](const std::string& d) -> std::string {
    checked.push_back(d);
    return checked.size() == 1 ? "missed on purpose" : "";
  };
  const RetriedTraining r = trainWithRetries(sim, task, config, handGaitParams(), dir, 2, check);
  EXPECT_FALSE(r.stopped);
  EXPECT_EQ(r.attempt, 1);
  EXPECT_EQ(r.dir, dir + "_retry1");
  ASSERT_EQ(checked, (std::vector<std::string>{dir, dir + "_retry1"}));
  ASSERT_EQ(r.misses.size(), 1u);
  EXPECT_EQ(r.misses[0], dir + ": missed on purpose");
  EXPECT_EQ(r.episodes, 2 * plannedEpisodes(buildSchedule(config)));
  EXPECT_GT(r.wall_clock_s, 0.0);
  EXPECT_EQ(attemptRunSeed(dir), 5u);
  EXPECT_EQ(attemptRunSeed(dir + "_retry1"), 6u);
  EXPECT_FALSE(fs::exists(dir + "_retry2"));

  // Again: both attempts are finished, so no episode is run; both are checked again.
  checked.clear();
  long trained = 0;
  const RetriedTraining again = trainWithRetries(sim, task, config, handGaitParams(), dir, 2, check,
                                                 [&](const TrainerProgress&) { ++trained; });
  EXPECT_EQ(again.attempt, 1);
  EXPECT_EQ(checked.size(), 2u);
  EXPECT_EQ(trained, 0);
  EXPECT_EQ(again.episodes, r.episodes);  // counted from the checkpoints

  // Every attempt missing: none reached, each named.
  const RetriedTraining none =
      trainWithRetries(sim, task, config, handGaitParams(), dir, 1, [](const std::string&) { return std::string("no"); });
  EXPECT_EQ(none.attempt, -1);
  EXPECT_EQ(none.misses.size(), 2u);
  EXPECT_THROW(trainWithRetries(sim, task, config, handGaitParams(), dir, -1, check), std::invalid_argument);
  fs::remove_all(fs::path(dir).parent_path());
}

TEST(RetriedTraining, AttemptFoldersAndSeeds) {
  EXPECT_EQ(attemptDir("/a/segment_2", 0), "/a/segment_2");
  EXPECT_EQ(attemptDir("/a/segment_2", 3), "/a/segment_2_retry3");
  EXPECT_EQ(attemptSeed(7, 0), 7u);
  EXPECT_EQ(attemptSeed(7, 2), 9u);
}

}  // namespace

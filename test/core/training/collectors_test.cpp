// Compensator collectors (TrainConfig::compensator_collectors): K episodes at a time explore with one
// snapshot of the learner, each in its own world and exploration stream, then the learner stores
// their transitions in episode order and updates. The run is the same for any thread count, resumes
// to the uninterrupted result, leaves the ES phases before it untouched, and K = 1 is the serial
// schedule (its fingerprint has no collectors key).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <string>

#include "asc_fish/core/training/asc_trainer.h"
#include "support/test_files.h"
#include "support/training_fixture.h"

using namespace asc_fish;

namespace {

TaskSpec shortTask() { return shortTask1(0.4, 4.0); }

// 3 compensator episodes: with 2 collectors a batch of 2 and a batch of 1.
TrainConfig collectorsConfig(int collectors, int threads, bool randomised) {
  TrainConfig c = tinyTrainConfig();
  c.compensator_episodes = 3;
  c.compensator_collectors = collectors;
  c.setThreads(threads);
  if (randomised) c.randomisation = std::string(ASC_FISH_SOURCE_DIR) + "/config/randomisation_compensator.yaml";
  return c;
}

std::string train(const std::string& name, const TrainConfig& c) {
  const FishSim sim(defaultModelPath());
  const std::string dir = freshTestDir("collectors_" + name);
  AscTrainer t(sim, shortTask(), c, handGaitParams(), dir);
  EXPECT_TRUE(t.run());
  return dir;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t end = text.find('\n', at);
    out.push_back(text.substr(at, end - at));
    at = end == std::string::npos ? text.size() : end + 1;
  }
  return out;
}

}  // namespace

TEST(Collectors, GiveTheSameFilesForOneAndTwoThreads) {
  const std::string one = train("threads1", collectorsConfig(2, 1, true));
  const std::string two = train("threads2", collectorsConfig(2, 2, true));
  for (const char* file : {"episodes.csv", "policy.bin", "cpg_params.yaml", "checkpoint/learner_3.bin"}) {
    const std::string a = slurp(one + "/" + file);
    EXPECT_FALSE(a.empty()) << file;
    EXPECT_TRUE(a == slurp(two + "/" + file)) << file << " depends on the thread count";
  }
}

TEST(Collectors, ChangeOnlyTheCompensatorEpisodesAndEachExploresOnItsOwn) {
  // Nominal worlds: what differs between the two episodes of a batch is their exploration.
  const std::vector<std::string> serial = lines(slurp(train("k1", collectorsConfig(1, 2, false)) + "/episodes.csv"));
  const std::vector<std::string> two = lines(slurp(train("k2", collectorsConfig(2, 2, false)) + "/episodes.csv"));
  ASSERT_EQ(serial.size(), two.size());
  ASSERT_EQ(serial.size(), 1u + 10 + 3 + 5);  // header, es0, sac1, es1
  for (std::size_t i = 0; i <= 10; ++i) EXPECT_EQ(serial[i], two[i]) << "es0 row " << i;
  ASSERT_NE(two[11].find("sac1"), std::string::npos);
  EXPECT_NE(two[11], serial[11]) << "the first collector explored with the learner's own stream";
  // The two episodes of the first batch share the CPG, the snapshot and the (nominal) world.
  const auto afterEpisode = [](const std::string& row) { return row.substr(row.find(',')); };
  EXPECT_NE(afterEpisode(two[11]), afterEpisode(two[12])) << "two collectors explored alike";
}

TEST(Collectors, AStoppedRunResumesToTheUninterruptedResult) {
  const FishSim sim(defaultModelPath());
  const TrainConfig c = collectorsConfig(2, 2, true);
  const std::string full = train("full", c), dir = freshTestDir("collectors_resumed");
  {
    AscTrainer first(sim, shortTask(), c, handGaitParams(), dir);
    ASSERT_FALSE(first.run(nullptr, nullptr, 2));  // es0 and sac1
  }
  AscTrainer resumed(sim, shortTask(), c, handGaitParams(), dir);
  ASSERT_TRUE(resumed.resumed());
  ASSERT_TRUE(resumed.run());
  EXPECT_EQ(slurp(full + "/episodes.csv"), slurp(dir + "/episodes.csv"));
  EXPECT_TRUE(slurp(full + "/policy.bin") == slurp(dir + "/policy.bin"));
  // Another collector count is another run.
  try {
    AscTrainer other(sim, shortTask(), collectorsConfig(4, 2, true), handGaitParams(), dir);
    FAIL() << "resumed a run of 2 collectors with 4";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("compensator_collectors"), std::string::npos) << e.what();
  }
}

TEST(Collectors, TheKeyIsReadCheckedAndInTheFingerprintOnlyWhenSet) {
  EXPECT_EQ(trainConfigFromYaml(YAML::Load("{compensator_collectors: 4}"), "test").compensator_collectors, 4);
  EXPECT_FALSE(trainConfigToYaml(TrainConfig{})["compensator_collectors"]) << "a K = 1 run's fingerprint changed";
  EXPECT_EQ(trainConfigToYaml(collectorsConfig(3, 1, false))["compensator_collectors"].as<int>(), 3);
  for (const char* bad : {"{compensator_collectors: 0}", "{compensator_collectors: 257}"}) {
    try {
      trainConfigFromYaml(YAML::Load(bad), "test");
      ADD_FAILURE() << bad << " was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("compensator_collectors"), std::string::npos) << e.what();
    }
  }
}

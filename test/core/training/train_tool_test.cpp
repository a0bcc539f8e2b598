// What the training tools share: the --seed / --threads overrides reach every part of the config,
// -1 keeps the file's; a part trainer's progress line names the part and counts from 1, the
// trainer's gives elapsed and ETA in minutes; without --config a task trains its own train_config.
#include "asc_fish/core/training/train_tool.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

using namespace asc_fish;

TEST(TrainTool, SeedAndThreadOverridesReachEveryPartOrKeepTheFiles) {
  const TrainConfig file = trainConfigFromYaml(YAML::Load("{seed: 5, threads: 3}"), "test");
  TrainConfig kept = file;
  overrideSeedAndThreads(kept, -1, -1);
  EXPECT_EQ(kept.seed, 5u);
  EXPECT_EQ(kept.es.seed, 5u);
  EXPECT_EQ(kept.threads, 3);
  TrainConfig c = file;
  overrideSeedAndThreads(c, 9, 2);
  EXPECT_EQ(c.seed, 9u);
  EXPECT_EQ(c.es.seed, 9u);
  EXPECT_EQ(c.compensator.seed, 9u);
  EXPECT_EQ(c.threads, 2);
  EXPECT_EQ(c.es.threads, 2);
  TrainConfig zero = file;
  overrideSeedAndThreads(zero, 0, -1);  // seed 0 is a seed
  EXPECT_EQ(zero.compensator.seed, 0u);
  EXPECT_EQ(zero.threads, 3);
}

TEST(TrainTool, PartProgressNamesThePartCountingFromOne) {
  const auto phases = buildSchedule(trainConfigFromYaml(YAML::Load("{rounds: 1}"), "test"));
  TrainerProgress p;
  p.phase = &phases[1];
  p.phase_index = 1;
  p.num_phases = static_cast<int>(phases.size());
  p.episode = 12;
  p.total_episodes = 40;
  p.score = -0.5;
  testing::internal::CaptureStdout();
  printPartProgress("segment", 0, 3, p);
  const std::string line = testing::internal::GetCapturedStdout();
  EXPECT_EQ(line.rfind("[segment 1/3] [compensator] phase 2/" + std::to_string(phases.size()), 0), 0u) << line;
  EXPECT_NE(line.find("episode   12/40  score -0.5000"), std::string::npos) << line;
}

TEST(TrainTool, ProgressLineNamesThePhaseAndGivesTimesInMinutes) {
  const auto phases = buildSchedule(trainConfigFromYaml(YAML::Load("{rounds: 1}"), "test"));
  TrainerProgress p;
  p.phase = &phases[0];
  p.num_phases = static_cast<int>(phases.size());
  p.episode = 3;
  p.total_episodes = 90;
  p.elapsed_s = 65.9;
  p.eta_s = 7.0;
  const std::string line = progressLine(p);
  EXPECT_EQ(line.rfind("[cpg] phase 1/" + std::to_string(phases.size()) + " es0    round 0  episode    3/90", 0), 0u)
      << line;
  EXPECT_NE(line.find("elapsed 1:05  ETA 0:07"), std::string::npos) << line;
}

static const std::string kPackageConfig = std::string(ASC_FISH_SOURCE_DIR) + "/config/";

// One rule names the training config a task trains with when none is given: the task file's
// train_config, else config/train.yaml; an explicit --config wins.
TEST(TrainTool, TheDefaultTrainConfigIsTheTasks) {
  const TaskSpec task1 = loadTaskSpec(kPackageConfig + "task1.yaml");
  EXPECT_EQ(trainConfigOf(task1), kPackageConfig + "train_track_prior.yaml");
  EXPECT_EQ(trainConfigOf(loadTaskSpec(kPackageConfig + "task2.yaml")), kPackageConfig + "train_track_k01_prior.yaml");
  EXPECT_EQ(trainConfigOf(loadTaskSpec(kPackageConfig + "task_waypoints.yaml")), kPackageConfig + "train.yaml");
  TrainToolFlags f;
  EXPECT_EQ(f.loadConfig(&task1).compensator.observation, "track");
  EXPECT_EQ(f.loadConfig().compensator.observation, loadTrainConfig(kPackageConfig + "train.yaml").compensator.observation);
  f.config = kPackageConfig + "train.yaml";
  EXPECT_EQ(f.loadConfig(&task1).rounds, loadTrainConfig(kPackageConfig + "train.yaml").rounds);
  EXPECT_NE(f.loadConfig(&task1).compensator.observation, "track");
}

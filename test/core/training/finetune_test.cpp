// Fine-tuning a finished training (training_start.h, docs/training.md "Fine-tuning"): `init` read
// as a gait or a results folder, a folder that is not a finished training refused naming it, a
// fine-tune that starts from the folder's controller (its first evaluation is the folder's final),
// a resume from another folder refused, and the shipped fine-tune configs within the budget and
// fitting the shipped policy.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>

#include "asc_fish/core/cpg/random_gait.h"
#include "asc_fish/core/training/asc_trainer.h"
#include "asc_fish/core/training/training_start.h"
#include "support/test_files.h"
#include "support/training_fixture.h"

using namespace asc_fish;
namespace fs = std::filesystem;

namespace {

TaskSpec shortTask() { return shortTask1(0.6, 6.0); }

// A finished tiny training (seed `seed`) in a fresh folder `name`.
std::string finishedTraining(const std::string& name, std::uint64_t seed) {
  const std::string dir = freshTestDir("finetune_" + name);
  TrainConfig c = tinyTrainConfig();
  c.setSeed(seed);
  FishSim sim(defaultModelPath());
  AscTrainer trainer(sim, shortTask(), c, handGaitParams(), dir);
  EXPECT_TRUE(trainer.run());
  return dir;
}

std::string refusal(const std::string& init) {
  try {
    trainingStart(init, 1);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

const std::string kConfig = std::string(ASC_FISH_SOURCE_DIR) + "/config/";

}  // namespace

TEST(Finetune, AGaitInitIsReadAsBeforeAndStartsNoCompensator) {
  const TrainingStart hand = trainingStart("hand", 1);
  EXPECT_TRUE(hand.from.empty());
  EXPECT_TRUE(hand.cpg.toVector() == handGaitParams().toVector());
  EXPECT_TRUE(trainingStart("random:3", 1).cpg.toVector() == randomCpgParams(3).toVector());
  EXPECT_TRUE(trainingStart("random", 7).cpg.toVector() == randomCpgParams(7).toVector());
  EXPECT_TRUE(trainingStart(handGaitPath(), 1).from.empty());
  EXPECT_THROW(trainingStart("random:x", 1), std::invalid_argument);
}

TEST(Finetune, AFolderThatIsNotAFinishedTrainingIsRefusedNamingIt) {
  const std::string empty = freshTestDir("finetune_not_results");
  fs::create_directories(empty);
  const std::string why = refusal(empty);
  EXPECT_NE(why.find(empty), std::string::npos) << why;
  EXPECT_NE(why.find("no cpg_params.yaml"), std::string::npos) << why;

  // A training still running: cpg_params.yaml after a phase, no summary.json yet.
  const std::string running = freshTestDir("finetune_running");
  {
    FishSim sim(defaultModelPath());
    AscTrainer trainer(sim, shortTask(), tinyTrainConfig(), handGaitParams(), running);
    ASSERT_FALSE(trainer.run(nullptr, nullptr, 1));
  }
  ASSERT_TRUE(fs::exists(running + "/cpg_params.yaml"));
  EXPECT_NE(refusal(running).find("no summary.json"), std::string::npos) << refusal(running);

  // A final controller with a compensator, and no policy.bin.
  const std::string lost = finishedTraining("lost_policy", 1);
  YAML::Node s = YAML::LoadFile(lost + "/summary.json");
  s["final_uses_compensator"] = true;
  std::ofstream(lost + "/summary.json") << s;
  fs::remove(lost + "/policy.bin");
  EXPECT_NE(refusal(lost).find("no policy.bin"), std::string::npos) << refusal(lost);
}

TEST(Finetune, AFinishedTrainingIsReadWithItsPolicyAndLastLearner) {
  const std::string dir = finishedTraining("source", 1);
  const TrainingStart t = trainingStart(dir, 1);
  ASSERT_FALSE(t.from.empty());
  EXPECT_TRUE(fs::path(t.from.dir).is_absolute());
  EXPECT_TRUE(t.cpg.toVector() == loadCpgParams(dir + "/cpg_params.yaml").toVector());
  EXPECT_EQ(t.from.policy_file, t.from.dir + "/policy.bin");
  const std::string learner = YAML::LoadFile(dir + "/checkpoint/state.yaml")["learner"].as<std::string>();
  EXPECT_EQ(t.from.learner_file, t.from.dir + "/checkpoint/" + learner);
  EXPECT_EQ(t.from.compensating, YAML::LoadFile(dir + "/summary.json")["final_uses_compensator"].as<bool>());
}

// The fine-tune's first evaluation (summary.json's `initial`, and its phase "init") is the source's
// `final`, in the same world: the same CPG, and the same compensator acting when it acted there.
TEST(Finetune, AFineTuneStartsFromTheFoldersFinalController) {
  const std::string source = finishedTraining("start", 1);
  const YAML::Node there = YAML::LoadFile(source + "/summary.json");
  const TrainingStart t = trainingStart(source, 1);
  const std::string dir = freshTestDir("finetune_run");
  FishSim sim(defaultModelPath());
  TrainConfig c = tinyTrainConfig();
  c.setSeed(5);
  {
    AscTrainer trainer(sim, shortTask(), c, t.cpg, dir, t.from);
    EXPECT_EQ(trainer.compensatorActive(), t.from.compensating);
    ASSERT_TRUE(trainer.run());
  }
  const YAML::Node here = YAML::LoadFile(dir + "/summary.json");
  EXPECT_EQ(here["init_from"].as<std::string>(), t.from.dir);
  for (const char* key : {"score", "speed_mps", "energy_j", "energy_per_m", "deviation_pct", "success"}) {
    EXPECT_EQ(here["initial"][key].as<std::string>(), there["final"][key].as<std::string>()) << key;
  }
  // The start is a candidate of the best verified: the fine-tune's final never scores below it.
  EXPECT_GE(here["final"]["score"].as<double>(), there["final"]["score"].as<double>() - 1e-9);
}

TEST(Finetune, AResumeFromAnotherFolderIsRefusedNamingIt) {
  const std::string a = finishedTraining("resume_a", 1), b = finishedTraining("resume_b", 2);
  const TrainingStart from_a = trainingStart(a, 1), from_b = trainingStart(b, 1);
  const std::string dir = freshTestDir("finetune_resume");
  FishSim sim(defaultModelPath());
  {
    AscTrainer trainer(sim, shortTask(), tinyTrainConfig(), from_a.cpg, dir, from_a.from);
    ASSERT_FALSE(trainer.run(nullptr, nullptr, 1));
  }
  try {
    // Same CPG as a's, so only the source tells the runs apart.
    AscTrainer trainer(sim, shortTask(), tinyTrainConfig(), from_a.cpg, dir, from_b.from);
    ADD_FAILURE() << "a fine-tune of " << a << " was resumed from " << b;
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("init_from"), std::string::npos) << e.what();
  }
  // Nor as a training from the same gait that is not a fine-tune.
  EXPECT_THROW(AscTrainer(sim, shortTask(), tinyTrainConfig(), from_a.cpg, dir), std::runtime_error);
  AscTrainer same(sim, shortTask(), tinyTrainConfig(), from_a.cpg, dir, from_a.from);
  EXPECT_TRUE(same.resumed());
  EXPECT_TRUE(same.run());
}

// The fine-tune and its two baselines: the same episodes, at most 100, and a compensator of the
// shipped task-1 config's sizes and law, so the shipped policy loads into each.
TEST(Finetune, TheShippedFineTuneConfigsShareOneBudgetAndTheShippedCompensator) {
  const TrainConfig shipped = loadTrainConfig(kConfig + "train_track_prior.yaml");
  const TrainConfig asc = loadTrainConfig(kConfig + "finetune.yaml");
  const long budget = plannedEpisodes(buildSchedule(asc));
  EXPECT_LE(budget, 100);
  EXPECT_TRUE(asc.randomisation.empty());
  std::vector<Module> modules;
  for (const Phase& p : buildSchedule(asc)) modules.push_back(p.module);
  EXPECT_EQ(modules, (std::vector<Module>{Module::kCpg, Module::kCompensator, Module::kCpg}));
  for (const char* name : {"experiments/finetune_es.yaml", "experiments/finetune_sac.yaml"}) {
    const TrainConfig c = loadTrainConfig(kConfig + name);
    EXPECT_EQ(plannedEpisodes(buildSchedule(c)), budget) << name;
    EXPECT_EQ(YAML::Dump(trainConfigToYaml(c)["compensator"]), YAML::Dump(trainConfigToYaml(asc)["compensator"])) << name;
    const std::vector<Phase> phases = buildSchedule(c);
    for (const Phase& p : phases) EXPECT_EQ(p.module, phases[0].module) << name << ": one module alone";
  }
  const CompensatorConfig a = asc.compensator, s = shipped.compensator;
  EXPECT_EQ(a.observation, s.observation);
  EXPECT_EQ(a.hidden_sizes, s.hidden_sizes);
  EXPECT_EQ(a.action_scale, s.action_scale);
  EXPECT_EQ(a.mirror, s.mirror);
  EXPECT_EQ(a.prior, s.prior);
  const TrainConfig k01 = loadTrainConfig(kConfig + "experiments/finetune_k01.yaml");
  EXPECT_EQ(k01.compensator.prior, loadTrainConfig(kConfig + "train_track_k01_prior.yaml").compensator.prior);
  EXPECT_EQ(plannedEpisodes(buildSchedule(k01)), budget);
}

// Repeated verification (TrainConfig::verify_repeats): on a backend whose episodes differ from run
// to run (a fish in a tank) each phase's controller runs its nominal episode several times and the
// best verified is the one that reached the target most often; in process, where the episode is the
// same every time, it runs once.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "asc_fish/core/training/episode_backend.h"
#include "asc_fish/core/training/trainer.h"
#include "support/test_files.h"
#include "support/training_fixture.h"

using namespace asc_fish;

namespace {

struct Scripted {
  bool success;
  double score;
};

// Training episodes score the CPG's closeness to a point (ES has something to climb); evaluations
// follow a script, in call order, shared across backends so a resumed trainer goes on with it.
class ScriptedBackend : public SerialBackend {
 public:
  ScriptedBackend(std::shared_ptr<std::vector<Scripted>> script, std::shared_ptr<int> calls, bool deterministic)
      : script_(std::move(script)), calls_(std::move(calls)), deterministic_(deterministic) {}
  std::string name() const override { return "scripted_test"; }
  std::string modelHash() const override { return "scripted"; }
  bool deterministicEvaluation() const override { return deterministic_; }
  EpisodeMetrics runEpisode(const CpgParams& p) override {
    EpisodeMetrics m;
    m.score = -(p.toVector().array() - 0.3).square().sum();
    m.total_reward = m.score;
    return m;
  }
  EpisodeMetrics evaluate(const CpgParams&, bool, std::vector<TrajectoryRow>*) override {
    EpisodeMetrics m;
    const int i = (*calls_)++;
    // Past the script (the results' evaluations): a reach.
    const Scripted s = i < static_cast<int>(script_->size()) ? (*script_)[i] : Scripted{true, 0.5};
    m.success = s.success;
    m.score = s.score;
    m.deviation_pct = s.success ? 0.5 : 2.0;
    return m;
  }
  void setLearning(bool) override {}
  void setCompensating(bool) override {}
  void savePolicy(const std::string& path) override { std::ofstream(path) << "policy"; }
  void loadPolicy(const std::string&) override {}
  void saveLearner(const std::string& path) override { std::ofstream(path) << "learner"; }
  void loadLearner(const std::string&) override {}

 private:
  std::shared_ptr<std::vector<Scripted>> script_;
  std::shared_ptr<int> calls_;
  bool deterministic_;
};

TrainConfig repeatsConfig(int repeats) {
  TrainConfig c = tinyTrainConfig();  // es0, sac1, es1
  c.verify_repeats = repeats;
  return c;
}

const Scripted F{false, 0.2}, T{true, 0.1};

}  // namespace

TEST(VerifyRepeats, TheBestIsTheControllerThatReachedMostOften) {
  // es0 reaches in 2 of 3 (its first misses), sac1 in 1 of 3 (its first reaches), es1 never.
  auto script = std::make_shared<std::vector<Scripted>>(std::vector<Scripted>{
      F, {true, 0.09}, {true, 0.07}, T, F, F, F, F, F});
  auto calls = std::make_shared<int>(0);
  ScriptedBackend backend(script, calls, false);
  const std::string dir = freshTestDir("verify_repeats_best");
  Trainer trainer(backend, shortTask1(0.4, 4.0), repeatsConfig(3), handGaitParams(), dir);
  ASSERT_TRUE(trainer.run());
  EXPECT_EQ(trainer.bestPhase(), "es0");
  // 3 phases x 3, then the results' initial and the final CPG alone (es0's: no compensator).
  EXPECT_EQ(*calls, 11);
  const YAML::Node s = YAML::LoadFile(dir + "/summary.json");
  EXPECT_EQ(s["verification"]["repeats"].as<int>(), 3);
  EXPECT_EQ(s["verification"]["final_nominal_successes"].as<int>(), 2);
  // es0's episode of median score stands for it.
  EXPECT_DOUBLE_EQ(s["after_es"]["score"].as<double>(), 0.09);
  // Every verification episode, in order, in verification.csv.
  ASSERT_EQ(trainer.verifications().size(), 9u);
  EXPECT_EQ(trainer.verifications()[3].phase, "sac1");
  EXPECT_EQ(trainer.verifications()[3].repeat, 1);
  EXPECT_EQ(trainer.verifications()[5].repeat, 3);
  EXPECT_EQ(trainer.verifications()[5].world, -1);
  const std::string csv = slurp(dir + "/verification.csv");
  EXPECT_EQ(csv.rfind("phase,world,repeat,success,deviation_pct,energy_per_m", 0), 0u) << csv;
  EXPECT_NE(csv.find("\nes0,-1,2,1,0.5,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\nes1,-1,3,0,2,"), std::string::npos) << csv;
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 10);
}

TEST(VerifyRepeats, OneEpisodeAPhaseChoosesOtherwise) {
  // The same first episodes, one per phase: es0 misses, sac1 reaches.
  auto script = std::make_shared<std::vector<Scripted>>(std::vector<Scripted>{F, T, F});
  auto calls = std::make_shared<int>(0);
  ScriptedBackend backend(script, calls, false);
  Trainer trainer(backend, shortTask1(0.4, 4.0), repeatsConfig(1), handGaitParams(),
                  freshTestDir("verify_repeats_one"));
  ASSERT_TRUE(trainer.run());
  EXPECT_EQ(trainer.bestPhase(), "sac1");
}

// tracker: true emulates a tank tracker in process; a backend whose episodes are a fish's refuses it.
TEST(VerifyRepeats, ABackendThatDoesNotEmulateATrackerRefusesTrackerTrue) {
  auto script = std::make_shared<std::vector<Scripted>>();
  ScriptedBackend backend(script, std::make_shared<int>(0), false);
  TrainConfig c = repeatsConfig(1);
  c.tracker = true;
  try {
    Trainer trainer(backend, shortTask1(0.4, 4.0), c, handGaitParams(), freshTestDir("verify_repeats_tracker"));
    ADD_FAILURE() << "tracker: true was accepted by a backend that does not emulate it";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("tracker"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("scripted_test"), std::string::npos) << e.what();
  }
}

TEST(VerifyRepeats, ADeterministicBackendRunsItsEpisodeOnce) {
  auto script = std::make_shared<std::vector<Scripted>>(std::vector<Scripted>{F, T, F});
  auto calls = std::make_shared<int>(0);
  ScriptedBackend backend(script, calls, true);
  const std::string dir = freshTestDir("verify_repeats_deterministic");
  Trainer trainer(backend, shortTask1(0.4, 4.0), repeatsConfig(3), handGaitParams(), dir);
  ASSERT_TRUE(trainer.run());
  EXPECT_EQ(trainer.bestPhase(), "sac1");
  EXPECT_EQ(*calls, 3 + 3);  // one a phase; initial, final CPG alone, final with the compensator
  EXPECT_EQ(YAML::LoadFile(dir + "/summary.json")["verification"]["repeats"].as<int>(), 1);
}

TEST(VerifyRepeats, AResumeKeepsTheBestsCounts) {
  // es0 reaches in 2 of 3 but its median-score episode misses: the checkpoint must keep the counts.
  auto script = std::make_shared<std::vector<Scripted>>(std::vector<Scripted>{
      {true, 0.05}, {false, 0.2}, {true, 0.3}, T, F, F, F, F, F});
  auto calls = std::make_shared<int>(0);
  const std::string dir = freshTestDir("verify_repeats_resume");
  {
    ScriptedBackend backend(script, calls, false);
    Trainer trainer(backend, shortTask1(0.4, 4.0), repeatsConfig(3), handGaitParams(), dir);
    ASSERT_FALSE(trainer.run(nullptr, nullptr, 1));  // es0 only, then a new process
  }
  ScriptedBackend backend(script, calls, false);
  Trainer trainer(backend, shortTask1(0.4, 4.0), repeatsConfig(3), handGaitParams(), dir);
  ASSERT_TRUE(trainer.resumed());
  ASSERT_TRUE(trainer.run());
  // sac1's 1 of 3 (reaching first, a higher score) does not beat the checkpoint's 2 of 3.
  EXPECT_EQ(trainer.bestPhase(), "es0");
  // es0's verifications came back with the checkpoint: none lost, none twice.
  ASSERT_EQ(trainer.verifications().size(), 9u);
  EXPECT_EQ(trainer.verifications()[0].phase, "es0");
  EXPECT_DOUBLE_EQ(trainer.verifications()[2].metrics.score, 0.3);
  EXPECT_EQ(trainer.verifications()[3].phase, "sac1");
}

TEST(VerifyRepeats, RefusedOutOfRangeAndOnlyInTheFingerprintWhenSet) {
  for (const char* bad : {"{verify_repeats: 0}", "{verify_repeats: 17}"}) {
    try {
      trainConfigFromYaml(YAML::Load(bad), "test");
      FAIL() << "accepted " << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("verify_repeats"), std::string::npos) << e.what();
    }
  }
  EXPECT_FALSE(trainConfigToYaml(TrainConfig{})["verify_repeats"]);
  EXPECT_EQ(trainConfigToYaml(trainConfigFromYaml(YAML::Load("{verify_repeats: 3}"), "test"))["verify_repeats"].as<int>(), 3);
}

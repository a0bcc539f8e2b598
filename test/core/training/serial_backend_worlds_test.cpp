// Randomised training over a SerialBackend (the graph backend's shape): the backend is handed, by
// applyWorld, the world InprocBackend runs each training episode in (one per ES generation, one
// per compensator episode, nominal for verifications and evaluations), so es0 through it equals
// the in-process randomised es0 row for row.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "asc_fish/core/training/asc_trainer.h"
#include "asc_fish/core/training/episode_backend.h"
#include "asc_fish/core/training/training_worlds.h"
#include "support/test_files.h"
#include "support/training_fixture.h"

using namespace asc_fish;

namespace {

const std::string kRandomisation = std::string(ASC_FISH_SOURCE_DIR) + "/config/randomisation.yaml";

TaskSpec shortTask() { return shortTask1(0.4, 4.0); }

TrainConfig tinyConfig(const std::string& randomisation) { return tinyRandomisedConfig(randomisation, 1); }

// One Rollout at a time in the world last applied, open loop or with the learner of a nominal
// InprocBackend acting on its mean (its learning episodes run there, nominal: only es0's rows are
// compared). Records every applyWorld.
class WorldsBackend : public SerialBackend {
 public:
  explicit WorldsBackend(const std::string& randomisation)
      : sim_(defaultModelPath()), inproc_(sim_, shortTask(), tinyConfig("")), rollout_(sim_, shortTask()) {
    if (!randomisation.empty()) {
      setTrainingWorlds(TrainingWorlds(randomisation, tinyConfig("").seed, worldParamsOf(*sim_.model())));
    }
  }
  std::string name() const override { return "worlds_test"; }
  std::string modelHash() const override { return inproc_.modelHash(); }
  EpisodeMetrics runEpisode(const CpgParams& p) override {
    if (learning_) return inproc_.runCompensatorEpisode(p, true, 0);
    if (compensating_) return inproc_.evaluate(p, true, nullptr);
    Rollout::Options o;
    o.world = world_.get();
    return rollout_.run(p, o).metrics;
  }
  void setLearning(bool on) override { learning_ = on; }
  void setCompensating(bool on) override { compensating_ = on; }
  void applyWorld(const EpisodeWorld* world) override {
    world_ = world ? std::make_unique<EpisodeWorld>(*world) : nullptr;
    applied.push_back(world_ ? std::make_shared<EpisodeWorld>(*world_) : nullptr);
  }
  void savePolicy(const std::string& path) override { inproc_.savePolicy(path); }
  void loadPolicy(const std::string& path) override { inproc_.loadPolicy(path); }
  void saveLearner(const std::string& path) override { inproc_.saveLearner(path); }
  void loadLearner(const std::string& path) override { inproc_.loadLearner(path); }

  std::vector<std::shared_ptr<EpisodeWorld>> applied;  // null: nominal

 private:
  FishSim sim_;
  InprocBackend inproc_;
  Rollout rollout_;
  std::unique_ptr<EpisodeWorld> world_;
  bool learning_ = false, compensating_ = false;
};

bool sameWorld(const EpisodeWorld& a, const EpisodeWorld& b) {
  return describe(a) == describe(b) && a.noise_seed == b.noise_seed && a.params.kp == b.params.kp &&
         a.params.wind == b.params.wind && a.start_offset.yaw == b.start_offset.yaw;
}

// The episode indices of the worlds applied, -1 for the nominal world.
std::vector<long> appliedKeys(const WorldsBackend& b, const TrainingWorlds& worlds) {
  std::vector<long> keys;
  for (const auto& w : b.applied) {
    long key = -1;
    for (long k = 0; w && k < 17; ++k) {
      const auto es = worlds.esGeneration(k), comp = worlds.compensatorEpisode(k);
      if ((es && sameWorld(*w, *es)) || (comp && sameWorld(*w, *comp))) key = k;
    }
    if (w && key < 0) key = -2;  // a world of no training episode
    keys.push_back(key);
  }
  return keys;
}

std::vector<long> trainWithPhases(const std::string& phases) {
  const std::string dir = freshTestDir("serial_worlds_phases_" + phases);
  std::filesystem::create_directories(dir);
  const std::string file = dir + "/randomisation.yaml";
  std::string text = slurp(kRandomisation);
  const std::size_t at = text.find("\nphases: all");
  EXPECT_NE(at, std::string::npos) << "the shipped file names its phases";
  text.replace(at + 1, std::string("phases: all").size(), "phases: " + phases);
  std::ofstream(file) << text;
  WorldsBackend backend(file);
  Trainer trainer(backend, shortTask(), tinyConfig(file), handGaitParams(), dir + "/run");
  EXPECT_TRUE(trainer.run());
  const FishSim sim(defaultModelPath());
  return appliedKeys(backend, TrainingWorlds(file, tinyConfig("").seed, worldParamsOf(*sim.model())));
}

}  // namespace

TEST(SerialBackendWorlds, PhasesChooseWhichEpisodesAreRandomised) {
  // compensator: es0 nominal (the first call sets it: the world in force is unknown), sac1's two
  // episodes drawn, nominal again from its verification on.
  EXPECT_EQ(trainWithPhases("compensator"), (std::vector<long>{-1, 10, 11, -1}));
  // es: the generations drawn, sac1 nominal like the verification before it.
  EXPECT_EQ(trainWithPhases("es"), (std::vector<long>{0, 5, -1, 12, -1}));
}

TEST(SerialBackendWorlds, EachTrainingEpisodeGetsInprocsWorldAndEvaluationsTheNominal) {
  WorldsBackend backend(kRandomisation);
  Trainer trainer(backend, shortTask(), tinyConfig(kRandomisation), handGaitParams(), freshTestDir("serial_worlds_calls"));
  ASSERT_TRUE(trainer.run());
  // es0: generations after 0 and 5 episodes, its verification; sac1: episodes 10 and 11, its
  // verification; es1: the generation after 12, its verification (the results' evaluations stay
  // in that nominal world: no call).
  const std::vector<long> expected = {0, 5, -1, 10, 11, -1, 12, -1};
  ASSERT_EQ(backend.applied.size(), expected.size());
  const FishSim sim(defaultModelPath());
  const TrainingWorlds worlds(kRandomisation, tinyConfig("").seed, worldParamsOf(*sim.model()));
  for (std::size_t i = 0; i < expected.size(); ++i) {
    if (expected[i] < 0) {
      EXPECT_EQ(backend.applied[i], nullptr) << "call " << i << " restores the nominal world";
      continue;
    }
    ASSERT_NE(backend.applied[i], nullptr) << "call " << i;
    const std::unique_ptr<EpisodeWorld> w =
        i == 3 || i == 4 ? worlds.compensatorEpisode(expected[i]) : worlds.esGeneration(expected[i]);
    EXPECT_TRUE(sameWorld(*backend.applied[i], *w)) << "call " << i << ": " << describe(*backend.applied[i]);
  }
  EXPECT_FALSE(sameWorld(*backend.applied[0], *backend.applied[1])) << "each generation has its own world";
}

TEST(SerialBackendWorlds, RandomisedEs0EqualsTheInProcessOne) {
  WorldsBackend backend(kRandomisation);
  Trainer serial(backend, shortTask(), tinyConfig(kRandomisation), handGaitParams(), freshTestDir("serial_worlds_rand"));
  ASSERT_TRUE(serial.run());
  const FishSim sim(defaultModelPath());
  TrainConfig two_threads = tinyConfig(kRandomisation);
  two_threads.threads = 2;
  AscTrainer inproc(sim, shortTask(), two_threads, handGaitParams(), freshTestDir("serial_worlds_inproc"));
  ASSERT_TRUE(inproc.run());
  WorldsBackend nominal_backend("");
  Trainer nominal(nominal_backend, shortTask(), tinyConfig(""), handGaitParams(), freshTestDir("serial_worlds_nominal"));
  ASSERT_TRUE(nominal.run());
  EXPECT_TRUE(nominal_backend.applied.empty()) << "a nominal training never changes the world";
  int differs = 0;
  for (std::size_t i = 0; i < 10; ++i) {
    ASSERT_EQ(serial.rows()[i].phase, "es0");
    EXPECT_EQ(serial.rows()[i].metrics.score, inproc.rows()[i].metrics.score) << "row " << i;
    EXPECT_EQ(serial.rows()[i].metrics.energy_j, inproc.rows()[i].metrics.energy_j) << "row " << i;
    EXPECT_EQ(serial.rows()[i].metrics.steps, inproc.rows()[i].metrics.steps) << "row " << i;
    differs += serial.rows()[i].metrics.score != nominal.rows()[i].metrics.score;
  }
  EXPECT_EQ(differs, 10) << "every randomised es0 episode differs from the nominal one";
}

TEST(SerialBackendWorlds, VerificationWorldsFollowEachPhasesNominalVerificationAndBothBackendsAgree) {
  TrainConfig c = tinyConfig(kRandomisation);
  c.verify_worlds = 2;
  WorldsBackend backend(kRandomisation);
  const std::string dir = freshTestDir("serial_worlds_verify");
  Trainer trainer(backend, shortTask(), c, handGaitParams(), dir);
  ASSERT_TRUE(trainer.run());
  const FishSim sim(defaultModelPath());
  const TrainingWorlds worlds(kRandomisation, c.seed, worldParamsOf(*sim.model()));
  // Per phase: its training worlds, the nominal verification, then verification worlds 0 and 1.
  int seen[2] = {0, 0};
  for (const auto& w : backend.applied) {
    for (int k = 0; k < 2; ++k) seen[k] += w && sameWorld(*w, *worlds.verification(k));
  }
  EXPECT_EQ(seen[0], 3) << "verification world 0 once in each of es0, sac1, es1";
  EXPECT_EQ(seen[1], 3);
  EXPECT_FALSE(sameWorld(*worlds.verification(0), *worlds.verification(1)));
  for (long e = 0; e < 17; ++e) {
    EXPECT_FALSE(sameWorld(*worlds.verification(0), *worlds.compensatorEpisode(e))) << "no training episode's world";
  }
  // In process too, each verification counts the nominal episode and the two worlds. (This fake's
  // compensator episodes run nominal, so the phases after es0 are not compared with it.)
  c.threads = 2;
  const std::string inproc_dir = freshTestDir("serial_worlds_verify_inproc");
  AscTrainer inproc(sim, shortTask(), c, handGaitParams(), inproc_dir);
  ASSERT_TRUE(inproc.run());
  for (const std::string& summary : {slurp(dir + "/summary.json"), slurp(inproc_dir + "/summary.json")}) {
    EXPECT_NE(summary.find("\"verification\": {\"worlds\": 2, \"final_successes\": "), std::string::npos) << summary;
    EXPECT_NE(summary.find("\"final_episodes\": 3"), std::string::npos) << summary;
  }
}

// The Trainer over a SerialBackend (the graph backend's shape), run on a backend that runs core
// Rollouts one at a time (what the graph reproduces in simulation): every planned episode is run,
// the compensator learns only in its phases, a run stopped mid-phase resumes from its checkpoint
// to the uninterrupted result, in another process or in this one.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "asc_fish/core/training/asc_trainer.h"
#include "support/test_files.h"
#include "support/training_fixture.h"
#include "asc_fish/core/training/episode_backend.h"
#include "asc_fish/core/util/stopped.h"

using namespace asc_fish;
namespace fs = std::filesystem;

namespace {

TaskSpec shortTask() { return shortTask1(0.4, 4.0); }

TrainConfig tinyConfig() {
  return trainConfigFromYaml(
      YAML::Load("{rounds: 1, es0_generations: 2, es_generations: 1, compensator_episodes: 2, es: {population: 4},"
                 " compensator: {update_after: 64, batch_size: 32}}"),
      "tiny");
}

// The graph backend's shape in process: one episode at a time, the compensator switched by
// setLearning/setCompensating, as the trainer node runs it through the topics, with a real learner
// (an InprocBackend of one thread); records what the trainer asked of it.
class RolloutBackend : public SerialBackend {
 public:
  RolloutBackend() : sim_(defaultModelPath()), inproc_(sim_, shortTask(), oneThread()) {}
  std::string name() const override { return "serial_test"; }
  std::string modelHash() const override { return inproc_.modelHash(); }
  EpisodeMetrics runEpisode(const CpgParams& p) override {
    ++episodes;
    if (learning) ++learning_episodes;
    if (compensating) ++compensated_episodes;
    if (learning && !compensating) ++learning_without_compensating;
    if (stop_after > 0 && episodes == stop_after && stop) {
      *stop = true;
      // A real fish: the stop came while the episode's start was in flight (a swim back).
      if (stop_in_start) throw Stopped("stopped during return " + std::to_string(episodes));
    }
    if (learning) return inproc_.runCompensatorEpisode(p, true, 0);
    return inproc_.evaluate(p, compensating, nullptr);
  }
  void setLearning(bool on) override {
    learning = on;
    calls += on ? "L" : "l";
  }
  void setCompensating(bool on) override { compensating = on; }
  void savePolicy(const std::string& path) override { inproc_.savePolicy(path); }
  void loadPolicy(const std::string& path) override { inproc_.loadPolicy(path); }
  void saveLearner(const std::string& path) override { inproc_.saveLearner(path); }
  void loadLearner(const std::string& path) override { inproc_.loadLearner(path); }
  int episodes = 0, learning_episodes = 0, stop_after = 0, compensated_episodes = 0, learning_without_compensating = 0;
  bool learning = false, compensating = false, stop_in_start = false;
  std::string calls;
  std::atomic<bool>* stop = nullptr;

 private:
  static TrainConfig oneThread() {
    TrainConfig c = tinyConfig();
    c.threads = 1;
    return c;
  }
  FishSim sim_;
  InprocBackend inproc_;
};

std::string freshDir(const std::string& name) { return freshTestDir("graph_trainer_" + name); }

}  // namespace

TEST(SerialBackend, RunsEveryPlannedEpisodeThroughTheBackend) {
  const std::string dir = freshDir("full");
  RolloutBackend backend;
  Trainer trainer(backend, shortTask(), tinyConfig(), handGaitParams(), dir);
  const long planned = plannedEpisodes(trainer.phases());
  ASSERT_EQ(planned, 2 * 5 + 2 + 1 * 5);  // es0: 2 x (4 + mean), sac1: 2, es1: 1 x 5
  long last = 0;
  ASSERT_TRUE(trainer.run([&](const TrainerProgress& p) {
    EXPECT_GT(p.episode, last);
    last = p.episode;
  }));
  EXPECT_EQ(trainer.episodes(), planned);
  EXPECT_EQ(last, planned);
  // Training episodes, one verification per phase, and the results' initial and final (CPG alone,
  // and with the best compensator when it is part of the best controller).
  const bool best_with_compensator = trainer.bestPhase() != "es0";
  EXPECT_EQ(backend.episodes, planned + 3 + 2 + (best_with_compensator ? 1 : 0));
  EXPECT_EQ(backend.learning_episodes, 2);
  // Open loop for es0 and its verification, as in process; the compensator acts from its first
  // phase on: sac1 (2) and its verification, es1 (5) and its verification, the final evaluation.
  EXPECT_EQ(backend.compensated_episodes, 2 + 1 + 5 + 1 + (best_with_compensator ? 1 : 0));
  EXPECT_EQ(backend.learning_without_compensating, 0);
  ASSERT_EQ(trainer.rows().size(), static_cast<size_t>(planned));
  EXPECT_EQ(trainer.rows()[10].phase, "sac1");
  EXPECT_EQ(trainer.rows()[10].module, Module::kCompensator);
  EXPECT_EQ(trainer.rows().back().phase, "es1");
  EXPECT_TRUE(fs::exists(dir + "/summary.json"));
  EXPECT_TRUE(fs::exists(dir + "/policy.bin"));
  EXPECT_NE(slurp(dir + "/summary.json").find("\"episodes\": " + std::to_string(planned)), std::string::npos);
}

TEST(SerialBackend, AStoppedRunResumesToTheUninterruptedResult) {
  const std::string full_dir = freshDir("ref"), dir = freshDir("resumed");
  {
    RolloutBackend backend;
    Trainer trainer(backend, shortTask(), tinyConfig(), handGaitParams(), full_dir);
    ASSERT_TRUE(trainer.run());
  }
  std::atomic<bool> stop{false};
  {
    RolloutBackend backend;
    backend.stop = &stop;
    backend.stop_after = 12;  // inside sac1 (episodes 1-10: es0, 11: its verification, 12-13: sac1)
    Trainer trainer(backend, shortTask(), tinyConfig(), handGaitParams(), dir);
    EXPECT_FALSE(trainer.run(nullptr, &stop));
    EXPECT_EQ(trainer.completedPhases(), 1);
    EXPECT_EQ(trainer.episodes(), 10) << "the unfinished phase is dropped";
  }
  RolloutBackend backend;
  Trainer trainer(backend, shortTask(), tinyConfig(), handGaitParams(), dir);
  EXPECT_TRUE(trainer.resumed());
  EXPECT_EQ(trainer.completedPhases(), 1);
  ASSERT_TRUE(trainer.run());
  EXPECT_EQ(slurp(dir + "/episodes.csv"), slurp(full_dir + "/episodes.csv"));
  EXPECT_EQ(slurp(dir + "/cpg_params.yaml"), slurp(full_dir + "/cpg_params.yaml"));
}

// A stop that ends an episode's start in flight (a real fish's swim back or wait for the operator)
// is a stop, not a failure: the run ends stopped, its unfinished phase dropped, and goes on from
// its checkpoint to the uninterrupted result, in es0 (no checkpoint yet) as in sac1.
TEST(SerialBackend, AStopDuringAnEpisodesStartIsAStopAndTheRunResumes) {
  const std::string full_dir = freshDir("start_stop_ref");
  {
    RolloutBackend backend;
    ASSERT_TRUE(Trainer(backend, shortTask(), tinyConfig(), handGaitParams(), full_dir).run());
  }
  for (const int at : {3, 12}) {
    const std::string dir = freshDir("start_stop_" + std::to_string(at));
    std::atomic<bool> stop{false};
    RolloutBackend backend;
    backend.stop = &stop;
    backend.stop_after = at;
    backend.stop_in_start = true;
    Trainer trainer(backend, shortTask(), tinyConfig(), handGaitParams(), dir);
    bool finished = true;
    ASSERT_NO_THROW(finished = trainer.run(nullptr, &stop)) << "stopped at episode " << at;
    EXPECT_FALSE(finished);
    EXPECT_EQ(trainer.completedPhases(), at == 3 ? 0 : 1);
    EXPECT_EQ(trainer.episodes(), at == 3 ? 0 : 10) << "the unfinished phase is dropped";
    stop = false;
    backend.stop_after = 0;
    ASSERT_TRUE(trainer.run(nullptr, &stop));
    EXPECT_EQ(slurp(dir + "/episodes.csv"), slurp(full_dir + "/episodes.csv")) << "stopped at episode " << at;
  }
}

TEST(SerialBackend, RefusesAnotherRunsCheckpoint) {
  const std::string dir = freshDir("other");
  {
    RolloutBackend backend;
    std::atomic<bool> stop{false};
    backend.stop = &stop;
    backend.stop_after = 12;
    Trainer trainer(backend, shortTask(), tinyConfig(), handGaitParams(), dir);
    EXPECT_FALSE(trainer.run(nullptr, &stop));
  }
  RolloutBackend backend;
  TrainConfig other = tinyConfig();
  other.seed = 7;
  EXPECT_THROW(Trainer(backend, shortTask(), other, handGaitParams(), dir), std::runtime_error);
}

// The graph backend drives the same CpgSearch as the in-process trainer: with es0's scan, phase
// es0 through a backend of core Rollouts gives the in-process trainer's rows, one for one.
TEST(SerialBackend, Es0WithTheScanEqualsTheInProcessEs0) {
  TrainConfig config = tinyConfig();
  config.rounds = 0;
  config.es0_search = "scan";
  config.es0_generations = 4;
  const CpgParams start = loadCpgParams(std::string(ASC_FISH_SOURCE_DIR) + "/config/cpg_poor_gait.yaml");
  RolloutBackend backend;
  Trainer graph(backend, shortTask(), config, start, freshDir("scan_graph"));
  ASSERT_TRUE(graph.run());
  FishSim sim(defaultModelPath());
  config.threads = 2;
  AscTrainer inproc(sim, shortTask(), config, start, freshDir("scan_inproc"));
  ASSERT_TRUE(inproc.run());
  ASSERT_EQ(graph.rows().size(), inproc.rows().size());
  ASSERT_EQ(graph.rows().size(), 4u * 5u);
  for (std::size_t i = 0; i < graph.rows().size(); ++i) {
    EXPECT_EQ(graph.rows()[i].metrics.score, inproc.rows()[i].metrics.score) << "row " << i;
    EXPECT_EQ(graph.rows()[i].metrics.energy_j, inproc.rows()[i].metrics.energy_j) << "row " << i;
  }
  EXPECT_EQ(graph.params(), inproc.params());
}

// ~stop then ~start in one process during a compensator phase, one episode at a time as through
// the graph: the phase restarts from the learner saved at its start (loaded back with
// loadLearner), so the run ends as the uninterrupted one, policy and all.
TEST(SerialBackend, AStopAndStartInOneProcessRestartsTheCompensatorPhaseFromItsStart) {
  const std::string ref = freshDir("restart_ref"), dir = freshDir("restart");
  {
    RolloutBackend backend;
    Trainer trainer(backend, shortTask(), tinyConfig(), handGaitParams(), ref);
    ASSERT_TRUE(trainer.run());
  }
  RolloutBackend backend;
  std::atomic<bool> stop{false};
  backend.stop = &stop;
  backend.stop_after = 12;  // the first sac1 episode (1-10: es0, 11: its verification)
  Trainer trainer(backend, shortTask(), tinyConfig(), handGaitParams(), dir);
  EXPECT_FALSE(trainer.run(nullptr, &stop));
  EXPECT_EQ(trainer.completedPhases(), 1);
  EXPECT_EQ(trainer.episodes(), 10);
  stop = false;
  ASSERT_TRUE(trainer.run(nullptr, &stop));
  EXPECT_EQ(backend.learning_episodes, 1 + 2) << "the stopped attempt's episode, then the phase again";
  EXPECT_EQ(slurp(dir + "/episodes.csv"), slurp(ref + "/episodes.csv"));
  EXPECT_TRUE(slurp(dir + "/policy.bin") == slurp(ref + "/policy.bin")) << "the stopped attempt leaked into the policy";
}

TEST(SerialBackend, RefusesCompensatorCollectorsNamingTheKey) {
  TrainConfig c = tinyConfig();
  c.compensator_collectors = 2;
  RolloutBackend backend;
  try {
    Trainer trainer(backend, shortTask(), c, handGaitParams(), freshDir("collectors"));
    FAIL() << "a one-at-a-time backend took compensator collectors";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("compensator_collectors = 2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("serial_test backend"), std::string::npos) << e.what();
  }
}

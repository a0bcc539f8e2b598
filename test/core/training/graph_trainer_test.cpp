// GraphTrainer: the graph backend's schedule, run on a backend that runs core Rollouts (what the
// graph reproduces in simulation): every planned episode is run, the compensator learns only in
// its phases, and a run stopped mid-phase resumes from its checkpoint to the uninterrupted result.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "asc_fish/core/training/asc_trainer.h"
#include "asc_fish/core/training/graph_trainer.h"
#include "asc_fish/core/episode/rollout.h"

using namespace asc_fish;
namespace fs = std::filesystem;

namespace {

TaskSpec shortTask() {
  TaskSpec t = loadTaskSpec(std::string(ASC_FISH_SOURCE_DIR) + "/config/task1.yaml");
  t.targets = {Eigen::Vector2d(0.4, 0.0)};
  t.time_limit = 4.0;
  return t;
}

TrainConfig tinyConfig() {
  return trainConfigFromYaml(
      YAML::Load("{rounds: 1, es0_generations: 2, es_generations: 1, compensator_episodes: 2, es: {population: 4}}"),
      "tiny");
}

CpgParams handGait() { return loadCpgParams(std::string(ASC_FISH_SOURCE_DIR) + "/config/cpg_hand_gait.yaml"); }

// Runs each episode in process; records what the trainer asked of the compensator.
class RolloutBackend : public EpisodeBackend {
 public:
  RolloutBackend() : sim_(defaultModelPath()), rollout_(sim_, shortTask()) {}
  EpisodeMetrics runEpisode(const CpgParams& p) override {
    ++episodes;
    if (learning) ++learning_episodes;
    if (compensating) ++compensated_episodes;
    if (learning && !compensating) ++learning_without_compensating;
    if (stop_after > 0 && episodes == stop_after && stop) *stop = true;
    return rollout_.run(p).metrics;
  }
  void setLearning(bool on) override {
    learning = on;
    calls += on ? "L" : "l";
  }
  void setCompensating(bool on) override { compensating = on; }
  void savePolicy(const std::string& path) override { std::ofstream(path) << "policy " << episodes; }
  void loadPolicy(const std::string& path) override {
    if (!fs::exists(path)) throw std::runtime_error("no policy " + path);
    loaded = path;
  }
  void saveLearner(const std::string& path) override { std::ofstream(path) << "learner " << episodes; }
  void loadLearner(const std::string& path) override {
    if (!fs::exists(path)) throw std::runtime_error("no learner " + path);
    loaded = path;
  }
  int episodes = 0, learning_episodes = 0, stop_after = 0, compensated_episodes = 0, learning_without_compensating = 0;
  bool learning = false, compensating = true;
  std::string calls, loaded;
  std::atomic<bool>* stop = nullptr;

 private:
  FishSim sim_;
  Rollout rollout_;
};

std::string freshDir(const std::string& name) {
  const std::string d = ::testing::TempDir() + "graph_trainer_" + name;
  fs::remove_all(d);
  return d;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST(GraphTrainer, RunsEveryPlannedEpisodeThroughTheBackend) {
  const std::string dir = freshDir("full");
  RolloutBackend backend;
  GraphTrainer trainer(backend, shortTask(), tinyConfig(), handGait(), dir);
  const long planned = plannedEpisodes(trainer.phases());
  ASSERT_EQ(planned, 2 * 5 + 2 + 1 * 5);  // es0: 2 x (4 + mean), sac1: 2, es1: 1 x 5
  long last = 0;
  ASSERT_TRUE(trainer.run([&](const TrainerProgress& p) {
    EXPECT_GT(p.episode, last);
    last = p.episode;
  }));
  EXPECT_EQ(trainer.episodes(), planned);
  EXPECT_EQ(last, planned);
  // Training episodes plus the initial, after-es0 and final evaluations.
  EXPECT_EQ(backend.episodes, planned + 3);
  EXPECT_EQ(backend.learning_episodes, 2);
  // Open loop for the initial gait, es0 and the after-es0 evaluation, as in process; the
  // compensator acts from its first phase on: sac1 (2), es1 (5), the final evaluation.
  EXPECT_EQ(backend.compensated_episodes, 2 + 5 + 1);
  EXPECT_EQ(backend.learning_without_compensating, 0);
  ASSERT_EQ(trainer.rows().size(), static_cast<size_t>(planned));
  EXPECT_EQ(trainer.rows()[10].phase, "sac1");
  EXPECT_EQ(trainer.rows()[10].module, Module::kCompensator);
  EXPECT_EQ(trainer.rows().back().phase, "es1");
  EXPECT_TRUE(fs::exists(dir + "/summary.json"));
  EXPECT_TRUE(fs::exists(dir + "/policy.bin"));
  EXPECT_NE(slurp(dir + "/summary.json").find("\"episodes\": " + std::to_string(planned)), std::string::npos);
}

TEST(GraphTrainer, AStoppedRunResumesToTheUninterruptedResult) {
  const std::string full_dir = freshDir("ref"), dir = freshDir("resumed");
  {
    RolloutBackend backend;
    GraphTrainer trainer(backend, shortTask(), tinyConfig(), handGait(), full_dir);
    ASSERT_TRUE(trainer.run());
  }
  std::atomic<bool> stop{false};
  {
    RolloutBackend backend;
    backend.stop = &stop;
    backend.stop_after = 14;  // inside sac1 (episodes 1: initial, 2-11: es0, 12: after es0, 13-14: sac1)
    GraphTrainer trainer(backend, shortTask(), tinyConfig(), handGait(), dir);
    EXPECT_FALSE(trainer.run(nullptr, &stop));
    EXPECT_EQ(trainer.completedPhases(), 1);
    EXPECT_EQ(trainer.episodes(), 10) << "the unfinished phase is dropped";
  }
  RolloutBackend backend;
  GraphTrainer trainer(backend, shortTask(), tinyConfig(), handGait(), dir);
  EXPECT_TRUE(trainer.resumed());
  EXPECT_EQ(trainer.completedPhases(), 1);
  ASSERT_TRUE(trainer.run());
  EXPECT_EQ(slurp(dir + "/episodes.csv"), slurp(full_dir + "/episodes.csv"));
  EXPECT_EQ(slurp(dir + "/cpg_params.yaml"), slurp(full_dir + "/cpg_params.yaml"));
}

TEST(GraphTrainer, RefusesAnotherRunsCheckpoint) {
  const std::string dir = freshDir("other");
  {
    RolloutBackend backend;
    std::atomic<bool> stop{false};
    backend.stop = &stop;
    backend.stop_after = 12;
    GraphTrainer trainer(backend, shortTask(), tinyConfig(), handGait(), dir);
    trainer.run(nullptr, &stop);
  }
  RolloutBackend backend;
  TrainConfig other = tinyConfig();
  other.seed = 7;
  EXPECT_THROW(GraphTrainer(backend, shortTask(), other, handGait(), dir), std::runtime_error);
}

// The graph backend drives the same CpgSearch as the in-process trainer: with es0's scan, phase
// es0 through a backend of core Rollouts gives the in-process trainer's rows, one for one.
TEST(GraphTrainer, Es0WithTheScanEqualsTheInProcessEs0) {
  TrainConfig config = tinyConfig();
  config.rounds = 0;
  config.es0_search = "scan";
  config.es0_generations = 4;
  const CpgParams start = loadCpgParams(std::string(ASC_FISH_SOURCE_DIR) + "/config/cpg_poor_gait.yaml");
  RolloutBackend backend;
  GraphTrainer graph(backend, shortTask(), config, start, freshDir("scan_graph"));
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

// AscTrainer: a short schedule end to end, and a run stopped after a phase resumes from its
// checkpoint to exactly the result of an uninterrupted run.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "asc_fish/core/training/asc_trainer.h"
#include "support/test_files.h"
#include "support/training_fixture.h"

using namespace asc_fish;
namespace fs = std::filesystem;

namespace {

TaskSpec shortTask() { return shortTask1(0.6, 6.0); }

std::string freshDir(const std::string& name) { return freshTestDir("asc_trainer_" + name); }

}  // namespace

TEST(AscTrainer, RunsTheScheduleAndWritesTheResultsFolder) {
  const std::string dir = freshDir("full");
  FishSim sim(defaultModelPath());
  AscTrainer trainer(sim, shortTask(), tinyTrainConfig(), handGaitParams(), dir);
  long last_episode = 0;
  int reports = 0;
  ASSERT_TRUE(trainer.run([&](const TrainerProgress& p) {
    EXPECT_GT(p.episode, last_episode);
    EXPECT_LE(p.episode, p.total_episodes);
    last_episode = p.episode;
    ++reports;
  }));
  const long planned = plannedEpisodes(trainer.phases());
  EXPECT_EQ(planned, 2 * 5 + 1 + 5);
  EXPECT_EQ(trainer.episodes(), planned);
  EXPECT_EQ(static_cast<long>(trainer.rows().size()), planned);
  EXPECT_GE(reports, 4);
  EXPECT_TRUE(trainer.compensatorActive());
  for (const char* f : {"summary.json", "episodes.csv", "cpg_params.yaml", "policy.bin", "initial/trajectory.csv",
                        "final/trajectory.csv", "checkpoint/state.yaml"}) {
    EXPECT_TRUE(fs::exists(dir + "/" + f)) << f;
  }
  const std::string summary = slurp(dir + "/summary.json");
  for (const char* key : {"\"initial\"", "\"final\"", "\"speed_mps\"", "\"energy_j\"", "\"energy_per_m\"",
                          "\"deviation_pct\"", "\"success\"", "\"episodes\": 16", "\"wall_clock_s\""}) {
    EXPECT_NE(summary.find(key), std::string::npos) << key << " in " << summary;
  }
  // ES keeps the best it evaluated, and the starting gait is among them: never worse than it started.
  const EpisodeMetrics start = trainer.evaluate(handGaitParams(), false, false).metrics;
  const EpisodeMetrics after = trainer.evaluate(trainer.params(), false, false).metrics;
  EXPECT_GE(after.score, start.score - 1e-12);
}

TEST(AscTrainer, AStoppedRunResumesFromItsCheckpointWithNothingLost) {
  FishSim sim(defaultModelPath());
  const std::string a = freshDir("uninterrupted"), b = freshDir("interrupted");
  {
    AscTrainer trainer(sim, shortTask(), tinyTrainConfig(), handGaitParams(), a);
    ASSERT_TRUE(trainer.run());
  }
  {
    AscTrainer trainer(sim, shortTask(), tinyTrainConfig(), handGaitParams(), b);
    EXPECT_FALSE(trainer.resumed());
    EXPECT_FALSE(trainer.run(nullptr, nullptr, /*max_phases=*/1));  // "killed" after phase es0
    EXPECT_EQ(trainer.completedPhases(), 1);
  }
  AscTrainer resumed(sim, shortTask(), tinyTrainConfig(), handGaitParams(), b);
  EXPECT_TRUE(resumed.resumed());
  EXPECT_EQ(resumed.completedPhases(), 1);
  EXPECT_EQ(resumed.episodes(), 10);
  ASSERT_TRUE(resumed.run());
  EXPECT_EQ(slurp(a + "/episodes.csv"), slurp(b + "/episodes.csv"));
  EXPECT_EQ(slurp(a + "/cpg_params.yaml"), slurp(b + "/cpg_params.yaml"));
}

// Killed after a compensator phase, the run goes on with the learner as it was: its networks, the
// optimisers' moments, the temperature, the replay buffer and the random stream, so the next
// compensator phase learns exactly as in the uninterrupted run.
TEST(AscTrainer, ARunKilledAfterACompensatorPhaseResumesWithTheWholeLearner) {
  FishSim sim(defaultModelPath());
  TrainConfig config = tinyTrainConfig();
  config.rounds = 2;  // es0, sac1, es1, sac2, es2
  const std::string a = freshDir("uninterrupted2"), b = freshDir("interrupted2");
  {
    AscTrainer trainer(sim, shortTask(), config, handGaitParams(), a);
    ASSERT_TRUE(trainer.run());
  }
  {
    AscTrainer trainer(sim, shortTask(), config, handGaitParams(), b);
    EXPECT_FALSE(trainer.run(nullptr, nullptr, /*max_phases=*/2));  // "killed" after sac1
  }
  AscTrainer resumed(sim, shortTask(), config, handGaitParams(), b);
  EXPECT_EQ(resumed.completedPhases(), 2);
  ASSERT_TRUE(resumed.run());
  EXPECT_EQ(slurp(a + "/episodes.csv"), slurp(b + "/episodes.csv"));
  EXPECT_EQ(slurp(a + "/cpg_params.yaml"), slurp(b + "/cpg_params.yaml"));
  EXPECT_TRUE(slurp(a + "/policy.bin") == slurp(b + "/policy.bin")) << "the final policies differ";
}

TEST(AscTrainer, AStopRequestMidPhaseDropsOnlyThatPhase) {
  FishSim sim(defaultModelPath());
  const std::string d = freshDir("stop");
  std::atomic<bool> stop{false};
  {
    AscTrainer trainer(sim, shortTask(), tinyTrainConfig(), handGaitParams(), d);
    ASSERT_FALSE(trainer.run(nullptr, nullptr, 1));
  }
  AscTrainer trainer(sim, shortTask(), tinyTrainConfig(), handGaitParams(), d);
  EXPECT_FALSE(trainer.run([&](const TrainerProgress&) { stop = true; }, &stop));
  EXPECT_EQ(trainer.completedPhases(), 1);
  EXPECT_EQ(trainer.episodes(), 10) << "the unfinished phase's episodes are not counted";
}

TEST(AscTrainer, ACheckpointOfAnotherConfigIsRefused) {
  FishSim sim(defaultModelPath());
  const std::string d = freshDir("other");
  {
    AscTrainer trainer(sim, shortTask(), tinyTrainConfig(), handGaitParams(), d);
    trainer.run(nullptr, nullptr, 1);
  }
  TrainConfig other = tinyTrainConfig();
  other.seed = 7;
  EXPECT_THROW(AscTrainer(sim, shortTask(), other, handGaitParams(), d), std::runtime_error);

  // This run's own checkpoint, but written in an older format: refused, saying so.
  const std::string state_path = d + "/checkpoint/state.yaml";
  YAML::Node state = YAML::LoadFile(state_path);
  state["format"] = 1;
  std::ofstream(state_path) << state;
  try {
    AscTrainer trainer(sim, shortTask(), tinyTrainConfig(), handGaitParams(), d);
    ADD_FAILURE() << "an old-format checkpoint was resumed";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("format version"), std::string::npos) << e.what();
  }
}

namespace {
TrainConfig scanConfig(int threads) {
  TrainConfig c = tinyTrainConfig();
  c.es0_search = "scan";
  c.es0_generations = 4;  // 3 scan generations, then one ES generation
  c.setThreads(threads);
  return c;
}
}  // namespace

TEST(AscTrainer, TheScanGivesTheSameRunForAnyThreadCount) {
  FishSim sim(defaultModelPath());
  const CpgParams start = loadCpgParams(std::string(ASC_FISH_SOURCE_DIR) + "/config/cpg_poor_gait.yaml");
  const std::string a = freshDir("scan1"), b = freshDir("scan3");
  AscTrainer one(sim, shortTask(), scanConfig(1), start, a), three(sim, shortTask(), scanConfig(3), start, b);
  ASSERT_TRUE(one.run());
  ASSERT_TRUE(three.run());
  EXPECT_EQ(one.episodes(), 4 * 5 + 1 + 5);
  EXPECT_EQ(slurp(a + "/episodes.csv"), slurp(b + "/episodes.csv"));
  EXPECT_EQ(one.params(), three.params());
}

// `final` is the best controller verified after each phase (reached the target, then score): never
// below after_es, and the results' cpg_params.yaml is that controller's.
TEST(AscTrainer, FinalIsTheBestVerifiedControllerNeverWorseThanAfterEs) {
  FishSim sim(defaultModelPath());
  TrainConfig config = tinyTrainConfig();
  config.rounds = 2;
  const std::string d = freshDir("best");
  AscTrainer trainer(sim, shortTask(), config, handGaitParams(), d);
  ASSERT_TRUE(trainer.run());
  const YAML::Node s = YAML::LoadFile(d + "/summary.json");
  // Reaching the target first, then the score: never worse than after es0 in that order.
  const bool final_ok = s["final"]["success"].as<bool>(), es_ok = s["after_es"]["success"].as<bool>();
  EXPECT_TRUE(final_ok || !es_ok);
  if (final_ok == es_ok) {
    EXPECT_GE(s["final"]["score"].as<double>(), s["after_es"]["score"].as<double>());
  }
  EXPECT_NEAR(s["final"]["score"].as<double>(), trainer.bestScore(), 1e-9);  // 10 digits in the JSON
  EXPECT_EQ(s["final_phase"].as<std::string>(), trainer.bestPhase());
  EXPECT_EQ(loadCpgParams(d + "/cpg_params.yaml"), trainer.bestParams());
  // Resumed after a compensator phase, the same best controller comes out.
  const std::string r = freshDir("best_resumed");
  {
    AscTrainer first(sim, shortTask(), config, handGaitParams(), r);
    ASSERT_FALSE(first.run(nullptr, nullptr, 2));
  }
  AscTrainer resumed(sim, shortTask(), config, handGaitParams(), r);
  ASSERT_TRUE(resumed.run());
  EXPECT_EQ(resumed.bestPhase(), trainer.bestPhase());
  EXPECT_EQ(slurp(d + "/cpg_params.yaml"), slurp(r + "/cpg_params.yaml"));
  EXPECT_TRUE(slurp(d + "/policy.bin") == slurp(r + "/policy.bin"));
}


namespace {

TrainConfig randomisedConfig(int threads) {
  TrainConfig c = tinyTrainConfig();
  c.randomisation = std::string(ASC_FISH_SOURCE_DIR) + "/config/randomisation.yaml";
  c.threads = threads;
  return c;
}

}  // namespace

TEST(AscTrainer, RandomisedTrainingIsThreadCountInvariantAndNotTheNominalOne) {
  FishSim sim(defaultModelPath());
  const std::string one = freshDir("rand1"), two = freshDir("rand2"), nominal = freshDir("rand_nominal");
  // The whole tiny schedule: ES phases (one world per generation) and a compensator phase.
  EXPECT_TRUE(AscTrainer(sim, shortTask(), randomisedConfig(1), handGaitParams(), one).run());
  EXPECT_TRUE(AscTrainer(sim, shortTask(), randomisedConfig(2), handGaitParams(), two).run());
  EXPECT_TRUE(AscTrainer(sim, shortTask(), tinyTrainConfig(), handGaitParams(), nominal).run());
  const std::string rows = slurp(one + "/episodes.csv");
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows, slurp(two + "/episodes.csv")) << "the worlds depend on the thread count";
  EXPECT_NE(rows, slurp(nominal + "/episodes.csv")) << "the randomised episodes ran in the nominal world";
  // A nominal checkpoint is another run for a randomised config: refused, not silently resumed.
  EXPECT_THROW(AscTrainer(sim, shortTask(), randomisedConfig(2), handGaitParams(), nominal), std::runtime_error);
}

TEST(AscTrainer, AMissingRandomisationFileIsNamed) {
  FishSim sim(defaultModelPath());
  TrainConfig c = tinyTrainConfig();
  c.randomisation = "/nonexistent/randomisation.yaml";
  try {
    AscTrainer trainer(sim, shortTask(), c, handGaitParams(), freshDir("rand_missing"));
    ADD_FAILURE() << "a missing randomisation file was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/randomisation.yaml"), std::string::npos) << e.what();
  }
}

// The fingerprint is the whole run: every key of the training config, the task, the initial gait
// and the model. A change in any refuses to resume, naming the first key that differs; the thread
// count is not part of it (the results do not depend on it).
TEST(AscTrainer, AResumeOfAChangedRunIsRefusedNamingTheFirstKeyThatDiffers) {
  FishSim sim(defaultModelPath());
  const std::string d = freshDir("fingerprint");
  {
    AscTrainer trainer(sim, shortTask(), tinyTrainConfig(), handGaitParams(), d);
    ASSERT_FALSE(trainer.run(nullptr, nullptr, 1));
  }
  const auto refusal = [&](const FishSim& s, const TaskSpec& task, const TrainConfig& config) -> std::string {
    try {
      AscTrainer trainer(s, task, config, handGaitParams(), d);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "resumed";
  };
  TrainConfig lr = tinyTrainConfig();
  lr.es.learning_rate = 0.02;
  EXPECT_NE(refusal(sim, shortTask(), lr).find("config.es.learning_rate is 0.05 there and 0.02 here"),
            std::string::npos)
      << refusal(sim, shortTask(), lr);
  TrainConfig comp = tinyTrainConfig();
  comp.compensator.gamma = 0.9;
  EXPECT_NE(refusal(sim, shortTask(), comp).find("config.compensator.gamma"), std::string::npos);
  TrainConfig ticks = tinyTrainConfig();
  ticks.updates_per_tick = 2;
  EXPECT_NE(refusal(sim, shortTask(), ticks).find("config.updates_per_tick"), std::string::npos);
  TaskSpec task = shortTask();
  task.time_limit = 7.0;
  EXPECT_NE(refusal(sim, task, tinyTrainConfig()).find("task."), std::string::npos) << refusal(sim, task, tinyTrainConfig());
  std::string xml = slurp(defaultModelPath());
  const std::string viscosity = "viscosity=\"0.0009\"";
  ASSERT_NE(xml.find(viscosity), std::string::npos);
  xml.replace(xml.find(viscosity), viscosity.size(), "viscosity=\"0.001\"");
  const FishSim other_model = FishSim::fromXmlString(xml);
  EXPECT_NE(refusal(other_model, shortTask(), tinyTrainConfig()).find("model_hash"), std::string::npos);
  TrainConfig threads = tinyTrainConfig();
  threads.setThreads(1);
  EXPECT_EQ(refusal(sim, shortTask(), threads), "resumed");
}

// ~stop then ~start in one process during a compensator phase: the phase starts again from the
// learner as it was when the phase began (no transition or update of the stopped attempt remains),
// so the run ends exactly as an uninterrupted one. sac1 is the case a checkpoint did not cover:
// before it the learner has never been saved.
TEST(AscTrainer, AStopAndStartInOneProcessRestartsTheCompensatorPhaseFromItsStart) {
  FishSim sim(defaultModelPath());
  TrainConfig config = tinyTrainConfig();
  config.compensator_episodes = 2;
  const std::string a = freshDir("restart_ref"), b = freshDir("restart");
  {
    AscTrainer trainer(sim, shortTask(), config, handGaitParams(), a);
    ASSERT_TRUE(trainer.run());
  }
  AscTrainer trainer(sim, shortTask(), config, handGaitParams(), b);
  std::atomic<bool> stop{false};
  bool stopped_once = false;
  const auto stop_in_sac1 = [&](const TrainerProgress& p) {
    if (p.phase->module == Module::kCompensator && !stopped_once) stop = stopped_once = true;
  };
  EXPECT_FALSE(trainer.run(stop_in_sac1, &stop));
  EXPECT_EQ(trainer.completedPhases(), 1);
  EXPECT_EQ(trainer.episodes(), 10);
  EXPECT_FALSE(trainer.compensatorActive());
  stop = false;
  ASSERT_TRUE(trainer.run(nullptr, &stop));
  EXPECT_EQ(slurp(a + "/episodes.csv"), slurp(b + "/episodes.csv"));
  EXPECT_EQ(slurp(a + "/cpg_params.yaml"), slurp(b + "/cpg_params.yaml"));
  EXPECT_TRUE(slurp(a + "/policy.bin") == slurp(b + "/policy.bin")) << "the stopped attempt leaked into the policy";
}

// Stopped in es0 with no checkpoint yet, the trainer starts again from nothing.
TEST(AscTrainer, AStopBeforeTheFirstCheckpointStartsAfresh) {
  FishSim sim(defaultModelPath());
  const std::string a = freshDir("afresh_ref"), b = freshDir("afresh");
  ASSERT_TRUE(AscTrainer(sim, shortTask(), tinyTrainConfig(), handGaitParams(), a).run());
  AscTrainer trainer(sim, shortTask(), tinyTrainConfig(), handGaitParams(), b);
  std::atomic<bool> stop{false};
  EXPECT_FALSE(trainer.run([&](const TrainerProgress&) { stop = true; }, &stop));
  EXPECT_EQ(trainer.completedPhases(), 0);
  EXPECT_EQ(trainer.episodes(), 0);
  EXPECT_TRUE(trainer.rows().empty());
  stop = false;
  ASSERT_TRUE(trainer.run(nullptr, &stop));
  EXPECT_EQ(slurp(a + "/episodes.csv"), slurp(b + "/episodes.csv"));
}

// Both backends write the same summary.json fields.
TEST(AscTrainer, TheSummaryNamesItsBackendAndEveryField) {
  FishSim sim(defaultModelPath());
  const std::string d = freshDir("summary");
  ASSERT_TRUE(AscTrainer(sim, shortTask(), tinyTrainConfig(), handGaitParams(), d).run());
  const YAML::Node s = YAML::LoadFile(d + "/summary.json");
  EXPECT_EQ(s["backend"].as<std::string>(), "inproc");
  for (const char* key : {"task", "initial", "after_es", "final", "final_cpg_only", "final_phase",
                          "final_uses_compensator", "last_phase", "es0_search", "episodes", "planned_episodes",
                          "wall_clock_s", "phases", "algorithm", "k_l", "seed", "threads"}) {
    EXPECT_TRUE(s[key]) << key;
  }
}

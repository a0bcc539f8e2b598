// Which training episodes a randomised training randomises (config/randomisation.yaml `phases`):
// with `compensator` the ES generations run in the nominal world (es0 bit-identical to a nominal
// run's) and the compensator episodes in drawn worlds; with `es` the other way round. The choice is
// part of the resume fingerprint, named when a resume is refused.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "asc_fish/core/training/asc_trainer.h"
#include "support/test_files.h"
#include "support/training_fixture.h"

using namespace asc_fish;

namespace {

TaskSpec shortTask() { return shortTask1(0.4, 4.0); }

TrainConfig tinyConfig(const std::string& randomisation) { return tinyRandomisedConfig(randomisation, 2); }

// The shipped file with its `phases: all` line replaced by `phases: <phases>` ("": left out).
std::string withPhases(const std::string& phases) {
  std::string text = slurp(defaultRandomisationConfigPath());
  const std::size_t at = text.find("\nphases: all");
  EXPECT_NE(at, std::string::npos) << "the shipped file names its phases";
  const std::size_t end = text.find('\n', at + 1);
  text.replace(at + 1, end - at - 1, phases.empty() ? "" : "phases: " + phases);
  return text;
}

// withPhases(phases) in a file of its own.
std::string randomisationFile(const std::string& name, const std::string& phases) {
  const std::string dir = freshTestDir("randomised_phases_" + name);
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/randomisation.yaml";
  std::ofstream(path) << withPhases(phases);
  return path;
}

std::vector<EpisodeRow> train(const std::string& name, const std::string& randomisation) {
  const FishSim sim(defaultModelPath());
  AscTrainer t(sim, shortTask(), tinyConfig(randomisation), handGaitParams(), freshTestDir("randomised_phases_run_" + name));
  EXPECT_TRUE(t.run());
  EXPECT_EQ(t.rows().size(), 17u);
  return t.rows();
}

bool sameEpisode(const EpisodeRow& a, const EpisodeRow& b) {
  return a.metrics.score == b.metrics.score && a.metrics.energy_j == b.metrics.energy_j &&
         a.metrics.steps == b.metrics.steps && a.metrics.total_reward == b.metrics.total_reward;
}

}  // namespace

TEST(RandomisedPhases, CompensatorLeavesEsNominalAndRandomisesTheCompensatorEpisodes) {
  const std::vector<EpisodeRow> nominal = train("nominal", "");
  const std::vector<EpisodeRow> comp = train("compensator", randomisationFile("compensator", "compensator"));
  for (std::size_t i = 0; i < 10; ++i) {
    ASSERT_EQ(comp[i].phase, "es0");
    EXPECT_TRUE(sameEpisode(comp[i], nominal[i])) << "es0 row " << i << " is the nominal one";
  }
  // The same CPG and the same learner start sac1 in both runs: only the worlds differ.
  for (std::size_t i = 10; i < 12; ++i) {
    ASSERT_EQ(comp[i].phase, "sac1");
    EXPECT_NE(comp[i].metrics.score, nominal[i].metrics.score) << "sac1 row " << i << " ran in a drawn world";
  }
}

TEST(RandomisedPhases, EsRandomisesTheGenerationsAsAllDoes) {
  const std::vector<EpisodeRow> nominal = train("nominal_es", "");
  const std::vector<EpisodeRow> all = train("all", randomisationFile("all", ""));
  const std::vector<EpisodeRow> es = train("es", randomisationFile("es", "es"));
  for (std::size_t i = 0; i < 10; ++i) {
    EXPECT_TRUE(sameEpisode(es[i], all[i])) << "es0 row " << i << " in the world `all` draws";
    EXPECT_FALSE(sameEpisode(es[i], nominal[i])) << "es0 row " << i << " is randomised";
  }
  // With `es` sac1 is nominal and with `all` randomised: after the same es0 they differ.
  EXPECT_NE(es[10].metrics.score, all[10].metrics.score);
}

TEST(RandomisedPhases, AreInTheResumeFingerprint) {
  const std::string file = randomisationFile("fingerprint", "all");
  const std::string dir = freshTestDir("randomised_phases_run_fingerprint");
  const FishSim sim(defaultModelPath());
  {
    AscTrainer t(sim, shortTask(), tinyConfig(file), handGaitParams(), dir);
    ASSERT_FALSE(t.run(nullptr, nullptr, 1));
  }
  {
    AscTrainer t(sim, shortTask(), tinyConfig(file), handGaitParams(), dir);
    EXPECT_TRUE(t.resumed());
  }
  std::ofstream(file) << withPhases("compensator");
  try {
    AscTrainer t(sim, shortTask(), tinyConfig(file), handGaitParams(), dir);
    FAIL() << "resumed a run randomised in other phases";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("randomised_phases is all there and compensator here"), std::string::npos)
        << e.what();
  }
}

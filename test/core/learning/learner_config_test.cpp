// A learner file holds the config it was made with, so a reader that was not given it (the
// sac_compensator node) learns exactly as the writer (the trainer) would; a learning reader refuses
// a file of another config, naming both.
#include "asc_fish/core/learning/learner_config.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "asc_fish/core/learning/compensator_observation.h"
#include "asc_fish/core/sim/fish_types.h"

namespace asc_fish {
namespace {

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / (name + "_" + std::to_string(getpid()) + ".bin")).string();
}

// What config/train_track_prior.yaml gives the trainer, every field away from its default.
CompensatorConfig trackConfig() {
  CompensatorConfig c;
  c.observation = "track";
  c.obs_dim = observationDim(c.observation);
  c.act_dim = kNumJoints;
  c.mirror = mirrorSigns(c.observation);
  c.prior = coursePrior(c.observation, 0.1, 0.02);
  c.prior_weight = 10.0;
  c.course_weight = 0.5;
  c.lr = 1e-3;
  c.initial_alpha = 0.01;
  c.initial_log_std = -3.0;
  c.random_steps = 7;
  c.update_after = 16;
  c.batch_size = 8;
  c.buffer_capacity = 500;
  c.seed = 42;
  return c;
}

TEST(LearnerConfig, TheFileHoldsEveryFieldOfTheConfig) {
  const CompensatorConfig c = trackConfig();
  const std::string path = tempPath("learner_config");
  makeCompensator(c)->saveLearner(path);
  const std::optional<CompensatorConfig> back = readLearnerConfig(path);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(compensatorConfigDifference(*back, c), "");
  EXPECT_EQ(back->seed, c.seed);
  ASSERT_TRUE(back->initial_log_std.has_value());
  EXPECT_EQ(*back->initial_log_std, -3.0);
  EXPECT_EQ(back->prior, c.prior);
  EXPECT_EQ(back->mirror, c.mirror);
  // A learner built from the file's config alone loads it and acts as the one that wrote it.
  const auto writer = makeCompensator(c);
  writer->saveLearner(path);
  const auto reader = makeCompensator(*back);
  reader->loadLearner(path);
  const Eigen::VectorXd obs = Eigen::VectorXd::Constant(c.obs_dim, 0.3);
  for (int k = 0; k < 20; ++k) EXPECT_EQ(reader->act(obs, false), writer->act(obs, false)) << "step " << k;
  std::remove(path.c_str());
}

TEST(LearnerConfig, DifferenceNamesTheFirstFieldButNotTheSeed) {
  CompensatorConfig a = trackConfig(), b = trackConfig();
  b.seed = 5;
  EXPECT_EQ(compensatorConfigDifference(a, b), "");
  b.lr = 3e-4;
  EXPECT_EQ(compensatorConfigDifference(a, b).rfind("lr ", 0), 0u) << compensatorConfigDifference(a, b);
  b = a;
  b.initial_log_std.reset();
  EXPECT_NE(compensatorConfigDifference(a, b).find("initial_log_std"), std::string::npos);
}

TEST(LearnerConfig, ALearningLearnerRefusesAFileOfAnotherConfigNamingBoth) {
  CompensatorConfig heading;
  heading.act_dim = kNumJoints;
  const CompensatorConfig track = trackConfig();
  try {
    adoptedLearnerConfig(heading, track, true, "/tmp/x.bin");
    FAIL() << "a learning learner took a file of another config";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("/tmp/x.bin"), std::string::npos) << m;
    EXPECT_NE(m.find("track observation, mirror, prior"), std::string::npos) << m;
    EXPECT_NE(m.find("heading observation"), std::string::npos) << m;
    EXPECT_NE(m.find("observation track / heading"), std::string::npos) << m;
  }
  // Not learning, the file's config is taken; the same config is taken either way; a version 1
  // file (no config) leaves the learner's own.
  EXPECT_EQ(compensatorConfigDifference(adoptedLearnerConfig(heading, track, false, "x"), track), "");
  EXPECT_EQ(compensatorConfigDifference(adoptedLearnerConfig(track, track, true, "x"), track), "");
  EXPECT_EQ(compensatorConfigDifference(adoptedLearnerConfig(heading, std::nullopt, true, "x"), heading), "");
}

TEST(LearnerConfig, StoredTransitionsComeBackInOrderInAppliedUnits) {
  CompensatorConfig c = trackConfig();
  c.buffer_capacity = 3;  // the ring wraps: the oldest is dropped
  const auto learner = makeCompensator(c);
  const Eigen::VectorXd obs = Eigen::VectorXd::Constant(c.obs_dim, 0.5);
  for (int k = 0; k < 4; ++k) {
    const Eigen::VectorXd a = Eigen::VectorXd::Constant(kNumJoints, 0.005 * k);
    learner->observe(obs * k, a, 0.1 * k, obs * (k + 1), k == 3);
  }
  const std::vector<StoredTransition> t = learner->storedTransitions();
  ASSERT_EQ(t.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    const int k = i + 1;
    EXPECT_NEAR(t[i].obs(0), 0.5 * k, 1e-6);
    EXPECT_NEAR(t[i].next_obs(0), 0.5 * (k + 1), 1e-6);
    EXPECT_NEAR(t[i].action(0), 0.005 * k, 1e-8);
    EXPECT_NEAR(t[i].reward, 0.1 * k, 1e-6);
    EXPECT_EQ(t[i].done, k == 3);
  }
}

TEST(LearnerConfig, ANonLearnerFileIsRefusedNamingIt) {
  const std::string path = tempPath("not_a_learner");
  makeCompensator(trackConfig())->save(path);  // a policy file, not a learner
  try {
    readLearnerConfig(path);
    FAIL() << "a policy file was read as a learner";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}

}  // namespace
}  // namespace asc_fish

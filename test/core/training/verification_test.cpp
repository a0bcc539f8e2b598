// Verification over randomised worlds (TrainConfig::verify_worlds): the rule that picks the best
// verified controller, the worlds it is verified in, and the refusals.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <stdexcept>
#include <string>

#include "asc_fish/core/training/asc_trainer.h"
#include "asc_fish/core/training/training_worlds.h"
#include "support/test_files.h"

using namespace asc_fish;

namespace {

const std::string kRandomisation = std::string(ASC_FISH_SOURCE_DIR) + "/config/randomisation.yaml";
const std::string kCompensatorOnly = std::string(ASC_FISH_SOURCE_DIR) + "/config/randomisation_compensator.yaml";

// {nominal episodes, nominal successes, episodes, successes, mean score}
TEST(Verification, TheNominalTargetFirstThenMoreSuccessesThenTheMeanScore) {
  EXPECT_TRUE(betterVerdict({1, 1, 9, 5, 0.10}, {1, 1, 9, 4, 0.14}));   // reached more often beats a higher score
  EXPECT_FALSE(betterVerdict({1, 1, 9, 4, 0.14}, {1, 1, 9, 5, 0.10}));
  EXPECT_TRUE(betterVerdict({1, 1, 9, 5, 0.12}, {1, 1, 9, 5, 0.11}));
  EXPECT_FALSE(betterVerdict({1, 1, 9, 5, 0.11}, {1, 1, 9, 5, 0.11}));  // a tie keeps the earlier phase
  // Measured (task 1, seed 4, before this rule): sac2 missed the nominal target (5.9 % deviation)
  // and was kept for reaching it in 3 of the 9 episodes; the nominal result must not be given up.
  EXPECT_TRUE(betterVerdict({1, 1, 9, 2, 0.14}, {1, 0, 9, 3, 0.12}));
  EXPECT_FALSE(betterVerdict({1, 0, 9, 3, 0.12}, {1, 1, 9, 2, 0.14}));
}

TEST(Verification, RepeatedNominalEpisodesCountAsARate) {
  // verify_repeats 3 on a fish: 2 of 3 nominal episodes beat 1 of 3 whatever the score.
  EXPECT_TRUE(betterVerdict({3, 2, 3, 2, 0.08}, {3, 1, 3, 1, 0.12}));
  EXPECT_FALSE(betterVerdict({3, 1, 3, 1, 0.12}, {3, 2, 3, 2, 0.08}));
  // Against a verdict of other counts (a checkpoint's one episode): the rates compare, 2/3 < 1/1.
  EXPECT_FALSE(betterVerdict({3, 2, 3, 2, 0.20}, {1, 1, 1, 1, 0.10}));
  EXPECT_TRUE(betterVerdict({3, 2, 3, 2, 0.20}, {1, 0, 1, 0, 0.30}));
  EXPECT_TRUE(betterVerdict({3, 3, 3, 3, 0.10}, {1, 1, 1, 1, 0.05}));  // equal rates: the score
}

TEST(Verification, TheWorldsAreFixedDrawnFromEveryQuantityAndNotTrainingEpisodes) {
  const FishSim sim(defaultModelPath());
  const WorldParams nominal = worldParamsOf(*sim.model());
  const TrainingWorlds all(kRandomisation, 1, nominal), comp(kCompensatorOnly, 1, nominal), none;
  ASSERT_NE(all.verification(0), nullptr);
  EXPECT_EQ(describe(*all.verification(3)), describe(*all.verification(3)));
  // `phases` chooses the training episodes only: the verification worlds are the file's.
  EXPECT_EQ(describe(*comp.verification(3)), describe(*all.verification(3)));
  EXPECT_EQ(comp.esGeneration(0), nullptr);
  EXPECT_NE(describe(*all.verification(0)), describe(*all.compensatorEpisode(0)));
  EXPECT_NE(describe(*all.verification(0)), describe(*all.verification(1)));
  EXPECT_EQ(none.verification(0), nullptr);
  // Another run seed, other worlds.
  EXPECT_NE(describe(*TrainingWorlds(kRandomisation, 2, nominal).verification(0)), describe(*all.verification(0)));
}

TEST(Verification, RefusedWithoutARandomisationFileAndOutOfRange) {
  const FishSim sim(defaultModelPath());
  TrainConfig c = trainConfigFromYaml(YAML::Load("{rounds: 0, es0_generations: 1, es: {population: 4}, verify_worlds: 4}"), "test");
  EXPECT_EQ(c.verify_worlds, 4);
  try {
    AscTrainer t(sim, loadTaskSpec(std::string(ASC_FISH_SOURCE_DIR) + "/config/task1.yaml"), c,
                 loadCpgParams(std::string(ASC_FISH_SOURCE_DIR) + "/config/cpg_hand_gait.yaml"),
                 freshTestDir("verification_refused"));
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("verify_worlds = 4 needs a randomisation file"), std::string::npos) << e.what();
  }
  try {
    trainConfigFromYaml(YAML::Load("{verify_worlds: -1}"), "test");
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("verify_worlds"), std::string::npos) << e.what();
  }
  // Not in a nominal run's fingerprint: earlier checkpoints resume.
  EXPECT_FALSE(trainConfigToYaml(TrainConfig{})["verify_worlds"]);
  EXPECT_EQ(trainConfigToYaml(c)["verify_worlds"].as<int>(), 4);
}

}  // namespace

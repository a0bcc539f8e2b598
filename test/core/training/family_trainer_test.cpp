// FamilyTrainer: one set per bearing, each trained from rest to its target, and the family file
// they make; the family spec's bad input refused naming the key.
#include "asc_fish/core/training/family_trainer.h"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/test_files.h"
#include "support/training_fixture.h"

using namespace asc_fish;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;
namespace fs = std::filesystem;

namespace {

const char* kSpec =
    "{name: tiny, sets: [{bearing_deg: 0, target: [0.6, 0.0]}, {bearing_deg: 30, target: [0.6, 0.05]}],"
    " reach_radius: 0.15, time_limit: 8.0, reward: {v_cap: 0.22, beta: 0.05}, rounds: 0, retries: 1}";

TEST(FamilyTrainer, TrainsASetPerBearingAndWritesTheFamilyFile) {
  FishSim sim(defaultModelPath());
  const std::string dir = freshTestDir("asc_fish_family_trainer_" + std::to_string(::getpid()));
  const FamilySpec spec = familySpecFromYaml(YAML::Load(kSpec), "spec");
  EXPECT_EQ(familySetTask(spec, 1).name, "tiny_set1");
  EXPECT_EQ(familySetTask(spec, 1).targets[0], Eigen::Vector2d(0.6, 0.05));
  FamilyTrainer trainer(sim, spec, tinyTrainConfig(), handGaitParams(), dir);
  const FamilyTrainResult r = trainer.run();
  ASSERT_TRUE(r.complete);
  TrainConfig es_only = tinyTrainConfig();
  es_only.rounds = 0;  // the spec's rounds
  EXPECT_EQ(r.episodes, 2 * plannedEpisodes(buildSchedule(es_only)));
  const BearingFamily f = loadBearingFamily(dir + "/family.yaml");
  ASSERT_EQ(f.sets.size(), 2u);
  EXPECT_NEAR(f.sets[1].bearing, M_PI / 6, 1e-9);
  EXPECT_EQ(f.sets[1].trained_for, Eigen::Vector2d(0.6, 0.05));
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(f.sets[i].params.toVector(), loadCpgParams(r.set_dirs[i] + "/cpg_params.yaml").toVector()) << i;
    EXPECT_TRUE(r.sets[i].success) << i;
  }
  EXPECT_EQ(r.set_dirs[0], dir + "/set_0");
  EXPECT_TRUE(fs::exists(dir + "/summary.json"));
  fs::remove_all(dir);
}

TEST(FamilyTrainer, BadSpecsAreRefusedNamingTheKey) {
  const auto refused = [](const std::string& text, const std::string& what) {
    EXPECT_THAT([&] { familySpecFromYaml(YAML::Load(text), "fam.yaml"); },
                ThrowsMessage<std::invalid_argument>(HasSubstr(what)))
        << text;
  };
  const std::string rest = ", reach_radius: 0.1, time_limit: 40, reward: {v_cap: 0.22, beta: 0.05}";
  refused("{sets: []" + rest + "}", "fam.yaml: 'sets' must be a non-empty list");
  refused("{sets: [{bearing_deg: 0, target: [2, 0]}], seeds: 3" + rest + "}", "unknown key 'seeds'");
  refused("{sets: [{bearing_deg: 0, target: [2]}]" + rest + "}", "sets[0]");
  refused("{sets: [{bearing_deg: 0, target: [2, 0]}, {bearing_deg: .nan, target: [1, 1]}]" + rest + "}",
          "sets[1].bearing");
  refused("{sets: [{bearing_deg: 10, target: [2, 0]}]" + rest + "}", "sets[0].bearing");
  refused("{sets: [{bearing_deg: 0, target: [2, 0]}, {bearing_deg: 0, target: [1, 1]}]" + rest + "}", "sets[1].bearing");
  refused("{sets: [{bearing_deg: 0, target: [0.05, 0]}]" + rest + "}", "sets[0].target");  // inside the reach radius
  refused("{sets: [{bearing_deg: 0, target: [.inf, 0]}]" + rest + "}", "sets[0].target");
  refused("{sets: [{bearing_deg: 0, target: [2, 0]}], rounds: 99" + rest + "}", "'rounds' = 99");
  refused("{sets: [{bearing_deg: 0, target: [2, 0]}], retries: -1" + rest + "}", "'retries' = -1");
  refused("{sets: [{bearing_deg: 0, target: [2, 0]}], reach_radius: -1, time_limit: 40, reward: {v_cap: 0.22, beta: 0.05}}",
          "reach_radius");
  // The package's spec is valid.
  EXPECT_NO_THROW(loadFamilySpec(std::string(ASC_FISH_SOURCE_DIR) + "/config/family.yaml"));
}

}  // namespace

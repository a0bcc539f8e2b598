#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "asc_fish/core/training/adversarial_schedule.h"

#include "asc_fish/core/learning/compensator_observation.h"
#include "asc_fish/core/sim/fish_sim.h"

using namespace asc_fish;

TEST(AdversarialSchedule, PhasesAlternateAfterAnOfflineEsPhase) {
  TrainConfig c = trainConfigFromYaml(YAML::Load("{rounds: 3, es0_generations: 10, es_generations: 2, "
                                                 "compensator_episodes: 5, es: {population: 8}}"),
                                      "test");
  const auto phases = buildSchedule(c);
  ASSERT_EQ(phases.size(), 7u);
  const char* names[] = {"es0", "sac1", "es1", "sac2", "es2", "sac3", "es3"};
  for (size_t i = 0; i < phases.size(); ++i) {
    EXPECT_EQ(phases[i].name, names[i]);
    EXPECT_EQ(phases[i].module, i % 2 == 0 ? Module::kCpg : Module::kCompensator);
    EXPECT_EQ(phases[i].round, static_cast<int>((i + 1) / 2));
  }
  // Each ES generation evaluates the population and the mean: 9 episodes.
  EXPECT_EQ(phases[0].episodes, 90);
  EXPECT_EQ(phases[1].episodes, 5);
  EXPECT_EQ(phases[2].episodes, 18);
  EXPECT_EQ(plannedEpisodes(phases), 90 + 3 * (5 + 18));
}

TEST(AdversarialSchedule, CompensatorOnlyBaselineIsOneCompensatorPhase) {
  const TrainConfig c = trainConfigFromYaml(YAML::Load("{mode: compensator_only, compensator_episodes: 40}"), "test");
  const auto phases = buildSchedule(c);
  ASSERT_EQ(phases.size(), 1u);
  EXPECT_EQ(phases[0].module, Module::kCompensator);
  EXPECT_EQ(plannedEpisodes(phases), 40);
}

TEST(AdversarialSchedule, ShippedConfigsStayWithinThePapersBudget) {
  for (const char* name : {"train.yaml", "experiments/train_course.yaml", "experiments/train_steer.yaml",
                           "experiments/train_steer_k01.yaml", "experiments/train_track.yaml", "experiments/train_track_k01.yaml",
                           "experiments/train_track_mirror.yaml", "experiments/train_track_k01_mirror.yaml",
                           "train_track_prior.yaml", "train_track_k01_prior.yaml"}) {
    const TrainConfig c = loadTrainConfig(std::string(ASC_FISH_SOURCE_DIR) + "/config/" + name);
    const auto phases = buildSchedule(c);
    EXPECT_GE(c.rounds, 3) << name << ": the paper trains for at least three rounds";
    EXPECT_LE(plannedEpisodes(phases), 1000) << name;
    // The budget of 1000 (the paper's) counts the verification episodes too (each phase: nominal + N).
    EXPECT_LE(plannedEpisodes(phases) + static_cast<long>(phases.size()) * (c.verify_worlds + 1), 1000) << name;
  }
  const TrainConfig steer = loadTrainConfig(std::string(ASC_FISH_SOURCE_DIR) + "/config/experiments/train_steer_k01.yaml");
  EXPECT_EQ(steer.compensator.observation, "steer");
  EXPECT_EQ(steer.compensator.action_scale, 0.1);
  ASSERT_TRUE(steer.compensator.initial_log_std.has_value());
  EXPECT_EQ(*steer.compensator.initial_log_std, -3.0);
  for (const char* name : {"experiments/train_track.yaml", "experiments/train_track_k01.yaml"}) {
    const TrainConfig track = loadTrainConfig(std::string(ASC_FISH_SOURCE_DIR) + "/config/" + name);
    EXPECT_EQ(track.compensator.observation, "track") << name;
    EXPECT_EQ(track.compensator.obs_dim, kTrackObsDim) << name;
  }
  // The course-law configs: the law of the gain measured to reach every world (task 1: 0.1 at K_l
  // 0.02; task 2: 1 at K_l 0.1), odd under the mirror, and pulled towards.
  for (const auto& [name, gain] : {std::pair<const char*, double>{"train_track_prior.yaml", 0.1}, {"train_track_k01_prior.yaml", 1.0}}) {
    const TrainConfig led = loadTrainConfig(std::string(ASC_FISH_SOURCE_DIR) + "/config/" + name);
    EXPECT_EQ(led.compensator.prior, coursePrior("track", gain, led.compensator.action_scale)) << name;
    EXPECT_EQ(led.compensator.mirror, mirrorSigns("track")) << name;
    EXPECT_GT(led.compensator.prior_weight, 0.0) << name;
  }
}

TEST(AdversarialSchedule, BadConfigsAreRefusedNamingTheField) {
  auto refused = [](const std::string& yaml, const std::string& field) {
    try {
      trainConfigFromYaml(YAML::Load(yaml), "cfg.yaml");
      ADD_FAILURE() << yaml << " was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  refused("{rounds: -1}", "rounds");
  refused("{es: {population: 7}}", "population");
  refused("{es: {sigma: 0}}", "sigma");
  refused("{compensator: {k_l: -0.02}}", "action_scale");
  refused("{compensator: {algorithm: ppo}}", "algorithm");
  refused("{roundz: 3}", "roundz");
  refused("{threads: 0}", "threads");
  refused("{mode: ppo_only}", "mode");
  refused("{rounds: three}", "rounds");
  refused("{es0_search: cma}", "es0_search = 'cma'");
  refused("{es: {optimizer: cma}}", "unknown key 'optimizer'");
  refused("{es0_search: scan, es0_generations: 3}", "es0_generations");
  refused("{compensator: {algorithm: ddpg, mirror: true}}", "compensator.mirror");
  refused("{compensator: {mirror: maybe}}", "mirror");
  EXPECT_EQ(trainConfigFromYaml(YAML::Load("{compensator: {observation: track, mirror: true}}"), "cfg.yaml").compensator.mirror,
            mirrorSigns("track"));
  EXPECT_TRUE(trainConfigFromYaml(YAML::Load("{compensator: {mirror: false}}"), "cfg.yaml").compensator.mirror.empty());
  refused("{compensator: {observation: track, course_prior: -0.1}}", "compensator.course_prior");
  refused("{compensator: {course_prior: 0.1}}", "course_prior");  // the heading observation holds no course error
  refused("{compensator: {algorithm: ddpg, observation: track, course_prior: 0.1}}", "compensator.course_prior");
  EXPECT_EQ(trainConfigFromYaml(YAML::Load("{compensator: {observation: track, k_l: 0.1, course_prior: 1.0}}"), "cfg.yaml")
                .compensator.prior,
            coursePrior("track", 1.0, 0.1));
  EXPECT_TRUE(trainConfigFromYaml(YAML::Load("{compensator: {observation: track, course_prior: 0}}"), "cfg.yaml")
                  .compensator.prior.empty());
  refused("{compensator: {observation: track, prior_weight: 1}}", "compensator.prior_weight");  // no prior to pull to
  refused("{compensator: {observation: track, course_prior: 0.1, prior_weight: -1}}", "compensator.prior_weight");
  EXPECT_EQ(trainConfigFromYaml(YAML::Load("{compensator: {observation: track, course_prior: 0.1, prior_weight: 3}}"), "cfg.yaml")
                .compensator.prior_weight,
            3.0);
  EXPECT_EQ(trainConfigFromYaml(YAML::Load("{es0_search: es}"), "cfg.yaml").es0_search, "es");
  EXPECT_EQ(trainConfigFromYaml(YAML::Load("{}"), "cfg.yaml").es0_search, "es");
}

// The resume fingerprint holds the whole config: a change of any key the YAML reader accepts
// changes the serialisation; the thread count does not (the results do not depend on it).
TEST(TrainConfig, EveryKeyOfTheYamlIsInItsSerialisation) {
  const auto text = [](const char* yaml) {
    YAML::Emitter out;
    out << trainConfigToYaml(trainConfigFromYaml(YAML::Load(yaml), "test"));
    return std::string(out.c_str());
  };
  const std::string base = text("{}");
  for (const char* change :
       {"{mode: compensator_only}", "{rounds: 2}", "{es0_generations: 31}", "{es0_search: scan}",
        "{es_generations: 7}", "{compensator_episodes: 21}", "{updates_per_tick: 2}", "{seed: 9}",
        "{randomisation: /elsewhere.yaml}", "{es: {population: 18}}", "{es: {sigma: 0.04}}",
        "{es: {learning_rate: 0.03}}", "{es: {weight_decay: 0.1}}", "{es: {sigma_decay: 0.9}}",
        "{es: {sigma_min: 0.01}}", "{es: {mirrored: false}}", "{es: {rank_shaping: false}}",
        "{es: {evaluate_mean: false}}", "{compensator: {algorithm: ddpg}}", "{compensator: {k_l: 0.03}}",
        "{compensator: {hidden: [16, 16]}}", "{compensator: {lr: 0.001}}", "{compensator: {batch_size: 64}}",
        "{compensator: {gamma: 0.9}}", "{compensator: {tau: 0.01}}", "{compensator: {update_after: 10}}",
        "{compensator: {random_steps: 5}}", "{compensator: {initial_alpha: 0.5}}",
        "{compensator: {auto_alpha: false}}", "{compensator: {exploration_noise: 0.2}}",
        "{compensator: {buffer_capacity: 1000}}", "{compensator: {target_entropy: -8}}",
        "{compensator: {initial_log_std: -3}}", "{compensator: {observation: track, mirror: true}}",
        "{compensator: {observation: track, course_prior: 0.1}}"}) {
    EXPECT_NE(text(change), base) << change << " is not in the serialisation";
  }
  EXPECT_EQ(text("{threads: 3}"), base);
  // An unset initial_log_std or mirror is not written: the runs before the keys resume as they did.
  EXPECT_EQ(base.find("initial_log_std"), std::string::npos);
  EXPECT_EQ(base.find("mirror:"), std::string::npos);
  EXPECT_EQ(base.find("prior:"), std::string::npos);
  EXPECT_NE(text("{compensator: {observation: track, mirror: true}}"), text("{compensator: {observation: track}}"));
  EXPECT_NE(text("{compensator: {observation: track, course_prior: 0.1}}"), text("{compensator: {observation: track}}"));
  EXPECT_NE(text("{compensator: {observation: track, course_prior: 0.1, prior_weight: 1}}"),
            text("{compensator: {observation: track, course_prior: 0.1}}"));
}

TEST(TrainConfig, ASeedOrThreadCountSetsEveryCopyOfIt) {
  TrainConfig c = trainConfigFromYaml(YAML::Load("{seed: 4, threads: 3}"), "test");
  EXPECT_EQ(c.es.seed, 4u);
  EXPECT_EQ(c.compensator.seed, 4u);
  EXPECT_EQ(c.es.threads, 3);
  c.setSeed(11);
  c.setThreads(1);
  EXPECT_EQ(c.seed, 11u);
  EXPECT_EQ(c.es.seed, 11u);
  EXPECT_EQ(c.compensator.seed, 11u);
  EXPECT_EQ(c.threads, 1);
  EXPECT_EQ(c.es.threads, 1);
  // The same run as a config file naming that seed: the fingerprint cannot tell them apart.
  YAML::Emitter a, b;
  a << trainConfigToYaml(c);
  b << trainConfigToYaml(trainConfigFromYaml(YAML::Load("{seed: 11}"), "test"));
  EXPECT_EQ(std::string(a.c_str()), std::string(b.c_str()));
}

namespace {

// A training config file `name` under the test's folder, holding `text`.
std::string writeConfig(const std::string& name, const std::string& text) {
  const std::filesystem::path p = std::filesystem::path(::testing::TempDir()) / "train_config_base" / name;
  std::filesystem::create_directories(p.parent_path());
  std::ofstream(p) << text;
  return p.string();
}

}  // namespace

TEST(TrainConfigBase, AConfigHoldsOnlyWhatDiffersFromItsBase) {
  writeConfig("base.yaml", "rounds: 3\nes_generations: 6\ncompensator: {k_l: 0.02, lr: 0.0003, observation: heading}\n");
  const TrainConfig c = loadTrainConfig(writeConfig("child.yaml", "base: base.yaml\nes_generations: 4\ncompensator: {lr: 0.001}\n"));
  EXPECT_EQ(c.rounds, 3);
  EXPECT_EQ(c.es_generations, 4);
  EXPECT_EQ(c.compensator.lr, 0.001);
  EXPECT_EQ(c.compensator.action_scale, 0.02);  // the base's, merged key by key
  EXPECT_EQ(c.compensator.observation, "heading");
}

TEST(TrainConfigBase, AnUnknownKeyIsRefusedNamingTheFileThatHoldsIt) {
  writeConfig("good_base.yaml", "rounds: 3\n");
  writeConfig("bad_base.yaml", "rounds: 3\ncompensator: {kl: 0.1}\n");
  auto refusal = [](const std::string& path) -> std::string {
    try {
      loadTrainConfig(path);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "loaded";
  };
  const std::string child = refusal(writeConfig("typo_child.yaml", "base: good_base.yaml\nround: 4\n"));
  EXPECT_NE(child.find("typo_child.yaml: unknown key 'round'"), std::string::npos) << child;
  const std::string base = refusal(writeConfig("child_of_bad.yaml", "base: bad_base.yaml\nrounds: 4\n"));
  EXPECT_NE(base.find("bad_base.yaml: compensator: unknown key 'kl'"), std::string::npos) << base;
  // The merged result is validated as one file: a value out of range in the child is named.
  const std::string range = refusal(writeConfig("bad_value.yaml", "base: good_base.yaml\nrounds: -1\n"));
  EXPECT_NE(range.find("rounds = -1"), std::string::npos) << range;
  const std::string missing = refusal(writeConfig("orphan.yaml", "base: gone.yaml\n"));
  EXPECT_NE(missing.find("orphan.yaml: base"), std::string::npos) << missing;
  EXPECT_NE(missing.find("gone.yaml"), std::string::npos) << missing;
}

TEST(TrainConfigBase, ARandomisationFileIsRelativeToTheFileThatNamesIt) {
  writeConfig("worlds.yaml", "enabled: false\n");
  writeConfig("randomised.yaml", "randomisation: worlds.yaml\n");
  const TrainConfig c = loadTrainConfig(writeConfig("deeper/child.yaml", "base: ../randomised.yaml\nseed: 2\n"));
  EXPECT_EQ(std::filesystem::path(c.randomisation),
            (std::filesystem::path(::testing::TempDir()) / "train_config_base" / "worlds.yaml").lexically_normal());
}

TEST(TrainConfigBase, TheExperimentsAreTheirBasesWithTheirDifferences) {
  const std::string dir = std::string(ASC_FISH_SOURCE_DIR) + "/config/";
  const TrainConfig nominal = loadTrainConfig(dir + "train.yaml");
  const TrainConfig course = loadTrainConfig(dir + "experiments/train_course.yaml");
  EXPECT_EQ(course.rounds, nominal.rounds);
  EXPECT_EQ(course.es.population, nominal.es.population);
  EXPECT_EQ(course.compensator_episodes, 40);
  EXPECT_EQ(course.compensator.observation, "course");
  EXPECT_EQ(std::filesystem::path(course.randomisation).filename(), "randomisation_compensator.yaml");
  EXPECT_TRUE(std::filesystem::exists(course.randomisation)) << course.randomisation;
  const TrainConfig mirror = loadTrainConfig(dir + "experiments/train_track_k01_mirror.yaml");
  EXPECT_EQ(mirror.compensator.observation, "track");  // from train_track.yaml, two bases up
  EXPECT_EQ(mirror.compensator.action_scale, 0.1);     // from train_track_k01.yaml
  EXPECT_EQ(mirror.compensator.mirror, mirrorSigns("track"));
  EXPECT_EQ(mirror.randomisation, course.randomisation);  // from train_course.yaml, four bases up
  // The shipped task-2 default is task 1's with K_l, the course weight and the law's gain changed.
  const TrainConfig task1 = loadTrainConfig(dir + "train_track_prior.yaml");
  const TrainConfig task2 = loadTrainConfig(dir + "train_track_k01_prior.yaml");
  EXPECT_EQ(task2.randomisation, task1.randomisation);
  EXPECT_EQ(task2.compensator.initial_log_std, task1.compensator.initial_log_std);
  EXPECT_EQ(task2.compensator.course_weight, 1.0);
  EXPECT_EQ(task2.compensator.prior_weight, 100.0);
}

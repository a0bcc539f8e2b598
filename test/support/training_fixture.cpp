#include "training_fixture.h"

#include <yaml-cpp/yaml.h>

#include "asc_fish/core/cpg/random_gait.h"

namespace asc_fish {

TrainConfig tinyTrainConfig() {
  return trainConfigFromYaml(YAML::Load("{rounds: 1, es0_generations: 2, es_generations: 1, compensator_episodes: 1,"
                                        " threads: 2, es: {population: 4},"
                                        " compensator: {update_after: 64, batch_size: 32}}"),
                             "tiny");
}

TrainConfig tinyRandomisedConfig(const std::string& randomisation, int threads) {
  TrainConfig c = tinyTrainConfig();
  c.compensator_episodes = 2;
  c.randomisation = randomisation;
  c.setThreads(threads);
  return c;
}

CpgParams handGaitParams() { return loadCpgParams(handGaitPath()); }

TaskSpec shortTask1(double target_x, double time_limit) {
  TaskSpec t = loadTaskSpec(std::string(ASC_FISH_SOURCE_DIR) + "/config/task1.yaml");
  t.targets = {Eigen::Vector2d(target_x, 0.0)};
  t.time_limit = time_limit;
  return t;
}

}  // namespace asc_fish

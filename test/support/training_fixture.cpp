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

CpgParams handGaitParams() { return loadCpgParams(handGaitPath()); }

}  // namespace asc_fish

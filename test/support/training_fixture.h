#pragma once
// The training tests' fixture (asc_trainer_test, path_trainer_test, the randomised ones): a schedule that runs end to
// end in seconds, and the hand gait it starts from.
#include <string>

#include "asc_fish/core/cpg/cpg_params.h"
#include "asc_fish/core/episode/task.h"
#include "asc_fish/core/training/adversarial_schedule.h"

namespace asc_fish {

// One round after a 2-generation es0 (population 4), one compensator episode per phase, 2 threads;
// the compensator starts updating after 64 transitions, in batches of 32.
TrainConfig tinyTrainConfig();
// tinyTrainConfig with two compensator episodes per phase, randomised by the file `randomisation`
// ("": nominal), on `threads` threads (the randomised-training tests).
TrainConfig tinyRandomisedConfig(const std::string& randomisation, int threads);
// config/cpg_hand_gait.yaml.
CpgParams handGaitParams();
// Task 1 with its target moved to (target_x, 0) and the time limit cut: episodes of seconds.
TaskSpec shortTask1(double target_x, double time_limit);

}  // namespace asc_fish

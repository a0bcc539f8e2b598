#pragma once
// The training tests' fixture (asc_trainer_test, path_trainer_test): a schedule that runs end to
// end in seconds, and the hand gait it starts from.
#include "asc_fish/core/cpg/cpg_params.h"
#include "asc_fish/core/episode/task.h"
#include "asc_fish/core/training/adversarial_schedule.h"

namespace asc_fish {

// One round after a 2-generation es0 (population 4), one compensator episode per phase, 2 threads;
// the compensator starts updating after 64 transitions, in batches of 32.
TrainConfig tinyTrainConfig();
// config/cpg_hand_gait.yaml.
CpgParams handGaitParams();
// Task 1 with its target moved to (target_x, 0) and the time limit cut: episodes of seconds.
TaskSpec shortTask1(double target_x, double time_limit);

}  // namespace asc_fish

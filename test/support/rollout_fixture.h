#pragma once
// The rollout tests' fixture (rollout_test, rollout_world_test): one fish model for the whole suite
// (compiling it is the slow part), the hand gait, and task 1 cut to a few seconds.
#include <gtest/gtest.h>

#include <string>

#include "asc_fish/core/cpg/cpg_params.h"
#include "asc_fish/core/episode/task.h"
#include "asc_fish/core/sim/fish_sim.h"

namespace asc_fish {

// Header only: the support library is linked into benchmarks too, which have no gtest.
class RolloutFixture : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { sim_ = new FishSim(defaultModelPath()); }
  static void TearDownTestSuite() {
    delete sim_;
    sim_ = nullptr;
  }
  static TaskSpec shortTask(double seconds) {
    TaskSpec t = loadTaskSpec(configDir() + "task1.yaml");
    t.time_limit = seconds;
    return t;
  }
  static std::string configDir() { return std::string(ASC_FISH_SOURCE_DIR) + "/config/"; }

  inline static FishSim* sim_ = nullptr;
  const CpgParams hand_ = loadCpgParams(configDir() + "cpg_hand_gait.yaml");
};

}  // namespace asc_fish

// writePhaseCheckpoint's clean-up of the checkpoint folder. Under MPI another rank keeps its own
// phase-start learner there and may be writing it while rank 0 checkpoints the phase before: rank 0
// removing it made that rank's rename fail (`mpirun -np 3 train_asc` under load ended with
// "cannot rename ...rank2.bin.tmp.tmp").
#include "asc_fish/core/training/checkpoint.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "asc_fish/core/cpg/cpg_params.h"
#include "support/test_files.h"

using namespace asc_fish;
namespace fs = std::filesystem;

TEST(PhaseCheckpoint, RemovesItsOwnOldLearnersAndPhaseStartButNotAnotherRanksFiles) {
  const std::string dir = freshTestDir("phase_checkpoint_cleanup");
  const std::string ckpt = dir + "/checkpoint";
  fs::create_directories(ckpt);
  for (const char* name : {"learner_1.bin", "phase_start_learner_1_abc.bin", "phase_start_learner_1_abc.bin.tmp",
                           "phase_start_learner_1_abc.rank2.bin", "phase_start_learner_1_abc.rank2.bin.tmp.tmp"}) {
    std::ofstream(ckpt + "/" + name) << "x";
  }
  YAML::Node state;
  state["completed_phases"] = 2;
  writePhaseCheckpoint(dir, state, 2, {}, CpgParams{}, "sac1",
                       [](const std::string& path) { std::ofstream(path) << "learner"; }, nullptr);
  EXPECT_TRUE(fs::exists(ckpt + "/learner_2.bin"));
  EXPECT_EQ(state["learner"].as<std::string>(), "learner_2.bin");
  EXPECT_TRUE(fs::exists(ckpt + "/state.yaml"));
  EXPECT_FALSE(fs::exists(ckpt + "/learner_1.bin"));
  EXPECT_FALSE(fs::exists(ckpt + "/phase_start_learner_1_abc.bin"));
  EXPECT_FALSE(fs::exists(ckpt + "/phase_start_learner_1_abc.bin.tmp"));
  EXPECT_TRUE(fs::exists(ckpt + "/phase_start_learner_1_abc.rank2.bin"));
  EXPECT_TRUE(fs::exists(ckpt + "/phase_start_learner_1_abc.rank2.bin.tmp.tmp"));
  EXPECT_TRUE(fs::exists(dir + "/cpg_params.yaml"));
}

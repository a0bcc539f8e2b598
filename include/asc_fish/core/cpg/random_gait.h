#pragma once
// A random initial gait for training from "any set of CPG parameters" (paper IV-B): every
// parameter drawn uniformly within its bounds, reproducibly from a seed. And the one reading of the
// tools' `--init` (train_asc, train_path, evaluate_paths) into the gait training starts from.
#include <cstdint>
#include <string>

#include "asc_fish/core/cpg/cpg_params.h"

namespace asc_fish {

CpgParams randomCpgParams(std::uint64_t seed);

// config/cpg_hand_gait.yaml of the source tree: the hand-tuned gait, the default start.
std::string handGaitPath();

// The initial gait an `init` names: "hand" (handGaitPath()), "random" (randomCpgParams of
// training_seed, so a run's seed also decides its start), "random:N" (randomCpgParams(N), N a whole
// number >= 0), or else a CPG parameter file. Throws std::invalid_argument naming the value for a
// malformed random:N, and what loadCpgParams throws for a file.
CpgParams initialGait(const std::string& init, std::uint64_t training_seed);

}  // namespace asc_fish

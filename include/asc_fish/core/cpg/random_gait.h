#pragma once
// A random initial gait for training from "any set of CPG parameters" (paper IV-B): every
// parameter drawn uniformly within its bounds, reproducibly from a seed.
#include <cstdint>

#include "asc_fish/core/cpg/cpg_params.h"

namespace asc_fish {

CpgParams randomCpgParams(std::uint64_t seed);

}  // namespace asc_fish

#pragma once
// BearingFamily: one CPG controller for any target (issue 16 part 2, a first measurement): two
// trained gaits, one that swims straight and one that turns left, and the right turn as the left
// one mirrored (the fish is left-right symmetric: q -> -q is o + A sin(wt + p) -> -o + A sin(wt + p
// + pi), the same wave half a period later about the negated offset, so in steady swimming the
// mirror of a gait is the gait with its offsets negated). Each tick the parameters are blended by
// the bearing e to the target (left positive): straight + w (turn - straight), w = min(|e| / e_sat, 1),
// turn = the left gait for e > 0, its mirror for e < 0. The Hopf CPG takes new parameters without a
// jump, so the blend is as smooth as the bearing.
#include "asc_fish/core/cpg/cpg_params.h"
#include "asc_fish/core/sim/fish_types.h"

namespace asc_fish {

// Offsets negated: the gait's mirror image.
CpgParams mirroredCpg(const CpgParams& p);

struct BearingFamily {
  CpgParams straight;
  CpgParams left;
  double saturation = 0.5235987755982988;  // rad: the bearing at which the turn gait is used alone

  // Throws CpgParamError for invalid gaits, std::invalid_argument for saturation <= 0.
  void validate() const;
  CpgParams at(double bearing) const;
};

}  // namespace asc_fish

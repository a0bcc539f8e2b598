#pragma once
// The hidden fish system identification is proven on (docs/system_identification.md): the nominal
// model with every non-zero fluid coefficient and K_p perturbed by 10-30 % in both directions, and
// the gaits it is recorded on. The perturbation is fixed here, not drawn, so every run of the proof
// (the tool, the test, the demo) fits the same fish.
#include <string>
#include <vector>

#include "asc_fish/core/cpg/travelling_wave.h"
#include "asc_fish/core/sim/world_params.h"

namespace asc_fish {

struct NamedGait {
  std::string name;
  TravellingWave gait;
};

// nominal with the hidden perturbation applied (the truth a fit should recover).
WorldParams hiddenFish(const WorldParams& nominal);
// Two gaits to fit on (the hand gait; a faster, smaller, turning one) and a third, unseen one
// (slower, larger, turning the other way) to validate on.
std::vector<NamedGait> fitGaits();
NamedGait unseenGait();

}  // namespace asc_fish

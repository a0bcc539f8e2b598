#pragma once
// The robustness grid of evaluate_robustness (docs/robustness.md): named worlds, each perturbing one
// quantity of the nominal world at the edges of the issue-14 goal ranges, so a failure points at its
// cause. Combinations are the seeded sample's job (WorldRandomiser).
//   nominal   the nominal world
//   fluid     fluid coefficients x0.8 / x1.2: body class, fin class, both            (6 worlds)
//   kp        servo K_p x0.75 / x1.25                                                (2)
//   mass      link masses and inertias x0.9 / x1.1 together                          (2)
//   current   water flowing at 1.5 and 3 cm/s towards 0, 45, ..., 315 deg (world x)  (16)
//   heading   start heading -10, -5, +5, +10 deg                                     (4)
//   delay     servo commands 1, 2 control ticks late                                 (2)
//   noise     the observation noise of `noise` (config/randomisation.yaml's), 3 seeds (3)
#include <string>
#include <vector>

#include "asc_fish/core/sim/episode_world.h"

namespace asc_fish {

struct NamedWorld {
  std::string family;  // "nominal", "fluid", ...
  std::string name;    // unique, e.g. "current_3cm_225deg"
  EpisodeWorld world;
};

std::vector<NamedWorld> robustnessGrid(const WorldParams& nominal, const ObservationNoise& noise);

}  // namespace asc_fish

#pragma once
// A trained policy as the rollouts' local module: its mean action on the observation it was trained
// with (CompensatorObserver of the policy's config().observation). Every in-process runner of a
// policy (trainer, path runner, evaluation tools) goes through this, so each builds the observation
// the same way the sac_compensator node does.
#include "asc_fish/core/episode/rollout.h"
#include "asc_fish/core/learning/compensator.h"

namespace asc_fish {

// nullptr gives an empty function (no compensation). The returned function holds the observer's
// state: use one per stream of episodes (its filter restarts when the episode time goes back).
// `policy` must outlive it.
CompensatorFn actingOnMean(Compensator* policy);

}  // namespace asc_fish

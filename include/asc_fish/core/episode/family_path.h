#pragma once
// The controller family on targets and paths (ROS-free): each tick the family's
// CPG parameters are its blend by the bearing from the pose to the waypoint in force (Rollout's
// cpg_params hook, as cpg_global does from fish/odom and fish/target), and a path runs as runPath
// runs one: a waypoint reached (or its finish line crossed) hands over to the next, the simulator,
// CPG and mux carrying on. No compensator, no retraining.
#include <functional>
#include <optional>

#include "asc_fish/core/cpg/bearing_family.h"
#include "asc_fish/core/episode/path.h"
#include "asc_fish/core/episode/path_rollout.h"

namespace asc_fish {

// The hook: family.at(bearing from `state`'s pose to `target`). `family` must outlive it.
std::function<std::optional<CpgParams>(const FishState&, const Eigen::Vector2d&)> familyCpgHook(
    const BearingFamily& family);

// `path` and retries_after_miss as for runPath (validated; TaskError naming what is wrong); one
// waypoint is a single target.
PathRunResult runFamilyPath(const FishSim& sim, const BearingFamily& family, const TaskSpec& path,
                            bool record_trajectory, int retries_after_miss = 0);

// The family's random paths (docs/family.md): 3-5 waypoints from rest at the origin heading +x,
// legs 1.5-4 m (the random targets' distances), the first leg's bearing and every turn uniform in
// +-180 deg (the random targets' bearings, now from wherever the previous waypoint was reached),
// reach radius 0.1 m, 60 s per waypoint. randomPath redraws a path until validatePath accepts it.
RandomPathOptions familyRandomPathOptions();

}  // namespace asc_fish

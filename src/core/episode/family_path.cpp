#include "asc_fish/core/episode/family_path.h"

#include <cmath>

#include "asc_fish/core/learning/compensator_observation.h"

namespace asc_fish {

std::function<std::optional<CpgParams>(const FishState&, const Eigen::Vector2d&)> familyCpgHook(
    const BearingFamily& family) {
  return [&family](const FishState& s, const Eigen::Vector2d& target) -> std::optional<CpgParams> {
    return family.at(headingError(s.pose, target));
  };
}

PathRunResult runFamilyPath(const FishSim& sim, const BearingFamily& family, const TaskSpec& path,
                            bool record_trajectory, int retries_after_miss) {
  family.validate();
  const SegmentPolicy p(family.sets[0].params, nullptr, familyCpgHook(family));
  return runPath(sim, path, std::vector<SegmentPolicy>(path.targets.size(), p), record_trajectory,
                 ServoMuxConfig{}, retries_after_miss);
}

RandomPathOptions familyRandomPathOptions() {
  RandomPathOptions o;
  o.waypoints_min = 3;
  o.waypoints_max = 5;
  o.leg_min = 1.5;
  o.leg_max = 4.0;
  o.first_bearing = M_PI;
  o.max_turn = M_PI;
  o.reach_radius = 0.1;
  o.time_limit = 60.0;
  return o;
}

}  // namespace asc_fish

#include "asc_fish/core/episode/policy_compensation.h"
#include "asc_fish/core/episode/path_rollout.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "asc_fish/core/episode/path.h"
#include "asc_fish/core/learning/compensator_observation.h"

namespace asc_fish {

PathRunResult runPath(const FishSim& sim, const TaskSpec& path, const std::vector<SegmentPolicy>& policies,
                      bool record_trajectory, const ServoMuxConfig& mux) {
  validatePath(path);
  if (policies.size() != path.targets.size()) {
    throw std::invalid_argument("runPath: " + std::to_string(policies.size()) + " segment policies for " +
                                std::to_string(path.targets.size()) + " waypoints");
  }
  PathRunResult out;
  std::shared_ptr<const RolloutStart> start;
  Pose2D pose = path.start;
  double t_offset = 0.0, e_offset = 0.0;
  for (std::size_t i = 0; i < path.targets.size(); ++i) {
    Rollout rollout(sim, segmentTask(path, static_cast<int>(i), pose), HopfCpg::Options{}, mux);
    Rollout::Options o;
    o.start = start.get();
    o.capture_end = true;
    o.record_trajectory = record_trajectory;
    o.cpg_params = policies[i].cpg_params;
    if (Compensator* c = policies[i].compensator) {
      o.compensator = actingOnMean(c);
    }
    const ServoMuxConfig& mc = rollout.mux().config();
    o.on_tick = [&](const RolloutTick& tick) {
      if (i == 0 && tick.step == 0) return;  // the mux's start from its safe pose
      const double k_l = mc.compensation_limit;
      const JointVector sum = tick.cpg_command + tick.compensation.cwiseMax(-k_l).cwiseMin(k_l);
      const JointVector want = sum.cwiseMax(mc.limits.lower).cwiseMin(mc.limits.upper);
      if ((want - tick.applied).cwiseAbs().maxCoeff() > 1e-12) {
        ++out.rate_limited_ticks;
        if (i > 0 && tick.step * rollout.sim().controlPeriod() < 0.5) ++out.rate_limited_after_switch;
      }
    };
    RolloutResult r = rollout.run(policies[i].params, o);
    const EpisodeMetrics& m = r.metrics;
    out.segments.push_back(m);
    if (m.success) ++out.reached;
    out.max_deviation_pct = std::max(out.max_deviation_pct, m.deviation_pct);
    out.energy_j += m.energy_j;
    out.progress_m += m.progress_m;
    out.duration_s += m.duration_s;
    if (record_trajectory) {
      // A segment's first row is the previous one's last: keep it once.
      for (std::size_t k = (i == 0 ? 0 : 1); k < r.trajectory.size(); ++k) {
        TrajectoryRow row = r.trajectory[k];
        row.state.time += t_offset;
        row.state.energy += e_offset;
        out.trajectory.push_back(row);
      }
    }
    t_offset += m.duration_s;
    e_offset += m.energy_j;
    const bool handed_over = m.reason == DoneReason::kReachedTarget || m.reason == DoneReason::kPassedTarget;
    if (!handed_over || !r.end) break;
    start = r.end;
    pose = start->pose;
    // The next waypoint must not be within reach of where this one ended (segmentTask refuses it).
    if (i + 1 < path.targets.size()) {
      const Eigen::Vector2d p(pose.x, pose.y);
      if ((path.targets[i + 1] - p).norm() <= path.reach_radius) {
        ++out.reached;  // reached on arrival: the graph's follower would count it on the same tick
        break;
      }
    }
  }
  out.success = out.reached == static_cast<int>(path.targets.size());
  out.energy_per_m = out.progress_m > 0.0 ? out.energy_j / out.progress_m : std::numeric_limits<double>::infinity();
  return out;
}

}  // namespace asc_fish

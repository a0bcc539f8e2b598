#include "asc_fish/core/episode/policy_compensation.h"
#include "asc_fish/core/episode/path_rollout.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "asc_fish/core/episode/path.h"
#include "asc_fish/core/learning/compensator_observation.h"

namespace asc_fish {

PathRunResult runPath(const FishSim& sim, const TaskSpec& path, const std::vector<SegmentPolicy>& policies,
                      bool record_trajectory, const ServoMuxConfig& mux, int retries_after_miss) {
  if (retries_after_miss < 0) throw std::invalid_argument("runPath: retries_after_miss must be >= 0");
  validatePath(path);
  if (policies.size() != path.targets.size()) {
    throw std::invalid_argument("runPath: " + std::to_string(policies.size()) + " segment policies for " +
                                std::to_string(path.targets.size()) + " waypoints");
  }
  PathRunResult out;
  std::shared_ptr<const RolloutStart> start;
  Pose2D pose = path.start;
  // What follows a reach or a miss is the follower's, as in fish_goal; each segment's Task sees the
  // same leg (segmentTask from where the follower's leg starts), so it ends on the follower's tick.
  WaypointFollower follower(Eigen::Vector2d(pose.x, pose.y), path.targets, path.reach_radius, retries_after_miss);
  double t_offset = 0.0, e_offset = 0.0;
  double first_leg = 0.0;  // m, from where the waypoint's first attempt started
  bool first = true;
  while (!follower.done()) {
    const std::size_t i = static_cast<std::size_t>(follower.index());
    const int attempt = follower.retries();  // 0: the waypoint's first
    const double leg = (path.targets[i] - Eigen::Vector2d(pose.x, pose.y)).norm();
    if (attempt == 0) first_leg = leg;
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
      if (first && tick.step == 0) return;  // the mux's start from its safe pose
      const double k_l = mc.compensation_limit;
      const JointVector sum = tick.cpg_command + tick.compensation.cwiseMax(-k_l).cwiseMin(k_l);
      const JointVector want = sum.cwiseMax(mc.limits.lower).cwiseMin(mc.limits.upper);
      if ((want - tick.applied).cwiseAbs().maxCoeff() > 1e-12) {
        ++out.rate_limited_ticks;
        if (!first && tick.step * rollout.sim().controlPeriod() < 0.5) ++out.rate_limited_after_switch;
      }
    };
    RolloutResult r = rollout.run(policies[i].params, o);
    const EpisodeMetrics& m = r.metrics;
    out.segments.push_back(m);
    out.segment_waypoint.push_back(static_cast<int>(i));
    out.energy_j += m.energy_j;
    out.progress_m += m.progress_m;
    out.duration_s += m.duration_s;
    if (record_trajectory) {
      // A segment's first row is the previous one's last: keep it once.
      for (std::size_t k = (first ? 0 : 1); k < r.trajectory.size(); ++k) {
        TrajectoryRow row = r.trajectory[k];
        row.state.time += t_offset;
        row.state.energy += e_offset;
        out.trajectory.push_back(row);
      }
    }
    t_offset += m.duration_s;
    e_offset += m.energy_j;
    first = false;
    const bool handed_over = m.reason == DoneReason::kReachedTarget || m.reason == DoneReason::kPassedTarget;
    WaypointEvent event = WaypointEvent::kNone;
    if (handed_over && r.end) {
      start = r.end;
      pose = start->pose;
      event = follower.update(Eigen::Vector2d(pose.x, pose.y));
      const bool agree = m.reason == DoneReason::kReachedTarget ? event == WaypointEvent::kReached
                                                                : event == WaypointEvent::kMissed || event == WaypointEvent::kRetry;
      if (!agree) throw std::logic_error("runPath: segment " + std::to_string(i) + " ended " + toString(m.reason) +
                                         " where the waypoint follower saw no such event");
    }
    // A waypoint's deviation is that of its last attempt, its end distance over the first attempt's
    // leg (a retry's own leg is short).
    if (event != WaypointEvent::kRetry) {
      const double dev = attempt == 0 ? m.deviation_pct : m.deviation_pct * leg / first_leg;
      out.max_deviation_pct = std::max(out.max_deviation_pct, dev);
    }
    if (event == WaypointEvent::kNone) break;  // a time limit or a divergence ends the path
    // A next waypoint already within reach of where this one ended is reached there, as fish_goal
    // counts it: it asks the follower again with the same position until nothing happens.
    while (!follower.done() && follower.update(Eigen::Vector2d(pose.x, pose.y)) != WaypointEvent::kNone) {
    }
  }
  out.retries = follower.totalRetries();
  out.reached = follower.reached();
  out.success = out.reached == static_cast<int>(path.targets.size());
  out.energy_per_m = out.progress_m > 0.0 ? out.energy_j / out.progress_m : std::numeric_limits<double>::infinity();
  return out;
}

}  // namespace asc_fish

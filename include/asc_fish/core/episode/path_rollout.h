#pragma once
// runPath: a path controller run in process as the graph runs it: one segment controller per
// waypoint, each segment a Rollout that goes on from the state the previous one ended in (the
// simulator, the CPG's oscillators and the mux carry on; the CPG only gets new parameters, the
// compensator a new policy). What follows a reach or a miss (finish line crossed outside the reach
// radius) is the graph's WaypointFollower's (path.h): the next waypoint, or after a miss with
// retries left the same one again; a time limit or a divergence ends the path.
#include <functional>
#include <optional>
#include <utility>
#include <vector>

#include "asc_fish/core/episode/rollout.h"
#include "asc_fish/core/learning/compensator.h"

namespace asc_fish {

struct SegmentPolicy {
  using CpgParamsFn = std::function<std::optional<CpgParams>(const FishState&, const Eigen::Vector2d&)>;
  SegmentPolicy() = default;
  SegmentPolicy(const CpgParams& p, Compensator* c, CpgParamsFn hook = {})
      : params(p), compensator(c), cpg_params(std::move(hook)) {}
  CpgParams params;
  Compensator* compensator = nullptr;  // not owned; null: the CPG alone
  // Rollout::Options::cpg_params for this segment (e.g. a controller family following the bearing
  // to the waypoint, family_path.h); empty: `params` throughout.
  CpgParamsFn cpg_params;
};

struct PathRunResult {
  // One per segment run (fewer than the waypoints if it ended early; a retried waypoint has one per attempt).
  std::vector<EpisodeMetrics> segments;
  std::vector<int> segment_waypoint;     // the waypoint each segment swam for
  int retries = 0;                       // segments that swam again for a missed waypoint
  int reached = 0;                       // waypoints reached within the reach radius
  bool success = false;                  // every waypoint reached
  // The worst waypoint's final deviation: its end distance to the waypoint over its leg (for a
  // retried waypoint, its last attempt's end over its first attempt's leg).
  double max_deviation_pct = 0.0;
  double energy_j = 0.0;
  double progress_m = 0.0;               // summed over segments
  double energy_per_m = 0.0;             // energy_j / progress_m (+inf when no progress)
  double duration_s = 0.0;
  // Ticks (after the path's first) in which the mux's rate limit changed the command: the sum
  // u_g + clamp(u_l) within the joint limits differed from what it sent. A switch of segment that
  // jumped the command would show here.
  long rate_limited_ticks = 0;
  // Of those, the ticks in the first 0.5 s after a switch of segment (what a switch would cause).
  long rate_limited_after_switch = 0;
  std::vector<TrajectoryRow> trajectory;  // the whole path, time and energy running on
};

// `path` is the path task (start, waypoints, reach radius, time limit per segment, reward); one
// policy per waypoint. Throws TaskError for a bad path, std::invalid_argument for a policy count
// that is not the waypoints' or retries_after_miss < 0.
// retries_after_miss: how often a missed waypoint (its finish line crossed outside the reach radius)
// is swum for again, a new segment for the same waypoint from where the line was crossed (its leg
// and finish line from there), before the path hands over to the next: the WaypointFollower's
// rule, fish_goal's ~retries. Each attempt has the path's time limit. The default 0 (hand over at
// once) is the trainers' (a segment is trained and verified on its first attempt);
// evaluate_family --retries and fish_goal ~retries default to 1.
PathRunResult runPath(const FishSim& sim, const TaskSpec& path, const std::vector<SegmentPolicy>& policies,
                      bool record_trajectory, const ServoMuxConfig& mux = ServoMuxConfig{},
                      int retries_after_miss = 0);

}  // namespace asc_fish

#pragma once
// Path: a route of waypoints reached in turn, split into sub-goals as the paper does ("subtasks of
// finite target points tracking ... the overall control law should be a combination"): segment i
// is the task of reaching waypoint i from wherever the fish reached waypoint i - 1. The rule that
// decides when a waypoint is reached or missed is the Task's (task.h, waypointEvent), and what
// happens then (the next waypoint, or the same one again after a miss) is the WaypointFollower's:
// runPath hands over with it and fish_goal runs it, so the core and the graph switch on the same tick.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "asc_fish/core/episode/task.h"
#include "asc_fish/core/sim/fish_types.h"

namespace asc_fish {

// kRetry: a miss (WaypointFollower only) after which the same waypoint is swum for again.
enum class WaypointEvent { kNone, kReached, kMissed, kRetry };

// kReached when the nose is within reach_radius of the target; kMissed when it has crossed the
// target's finish line (the line through it perpendicular to the leg from leg_start) outside it.
// Never kRetry.
WaypointEvent waypointEvent(const Eigen::Vector2d& nose, const Eigen::Vector2d& target,
                            const Eigen::Vector2d& leg_start, double reach_radius);

// Refuses (TaskError, the message starting with `who` and naming the waypoint) a path without a
// waypoint, a non-finite one, a first waypoint within reach_radius of the start, and a duplicate:
// any two waypoints within reach_radius of each other (reaching one would reach both).
void validateWaypoints(const Eigen::Vector2d& start, const std::vector<Eigen::Vector2d>& waypoints,
                       double reach_radius, const std::string& who);
// The index of the waypoint nearest to `target` (0 for an empty list) and that distance (m): the
// nodes map the waypoint in force on fish/target to its segment with it.
int nearestWaypoint(const std::vector<Eigen::Vector2d>& waypoints, const Eigen::Vector2d& target,
                    double* distance = nullptr);

// A task file as a path: TaskSpec::validate and validateWaypoints.
void validatePath(const TaskSpec& path);

// Segment i of the path: start `start` (where waypoint i - 1 was reached; the path's start for
// i = 0), the one target waypoint i, the path's reach radius, time limit and reward; named
// "<path>_segment<i>". Throws TaskError naming the segment (e.g. a waypoint within reach of where
// the previous one was reached).
TaskSpec segmentTask(const TaskSpec& path, int i, const Pose2D& start);

// A seeded random path (the evaluation's): start at the origin heading +x; waypoints_min..max
// waypoints (inclusive), each leg leg_min..leg_max m long; the first leg's bearing uniform in
// +-first_bearing (rad), each later leg turning by a uniform angle in +-max_turn from the previous
// leg (either way). Redrawn until validatePath accepts it. Path k of a seed depends on (seed, k) only.
struct RandomPathOptions {
  int waypoints_min = 3, waypoints_max = 5;
  double leg_min = 1.0, leg_max = 2.0;  // m
  double first_bearing = 0.0;           // rad
  double max_turn = 1.5707963267948966; // rad
  double reach_radius = 0.2;            // m
  double time_limit = 40.0;             // s per segment
  RewardParams reward;
};
// Throws std::invalid_argument naming the option (and the tools' flag for it): waypoints not
// 1 <= min <= max, a reach radius not > 0, legs not reach_radius < min <= max, a first bearing or
// turn outside 0..pi, a time limit not > 0. randomPath checks it first.
void validateRandomPathOptions(const RandomPathOptions& options);
TaskSpec randomPath(const RandomPathOptions& options, std::uint64_t seed, int k);

// At a switch of segment the new compensator's output fades in from the compensation in force:
// for kSwitchFadeSeconds the compensation is u_new + d (1 - s / kSwitchFadeSeconds), s the time
// since the switch and d = u_old - u_new at the switch's first tick, so the compensation moves at
// most |d| / kSwitchFadeSeconds <= 2 K_l / 0.2 s (0.2 rad/s) faster than the policies themselves.
// Without it a switch jumps u_l by up to 2 K_l in one tick, on top of the CPG's swing, and the
// mux's rate limit binds (measured on config/task_waypoints.yaml: 6 ticks, all at switches).
// The CPG needs none: new parameters only change the Hopf oscillators' targets. Rollout (a start
// state) and sac_compensator (~path_dir) both apply it.
constexpr double kSwitchFadeSeconds = 0.2;
JointVector switchFade(const JointVector& u_new, const JointVector& d, double since_switch);

// The waypoint in force, advanced on the nose's positions: the path's rule, which runPath hands over
// with and fish_goal runs. Each waypoint's leg, and so its finish line (waypointEvent), starts
// where the nose was when the previous waypoint was reached or missed (the route's start for the
// first), as segmentTask starts segment i there. A miss with retries left for that waypoint keeps
// it in force (kRetry), its leg then starting where it was missed, as runPath's retry segment does;
// a miss without, or a reach, hands over to the next waypoint. A Task of several targets (one
// controller trained for a whole route) starts each leg at the previous target instead: the finish
// line then turns by at most asin(reach_radius / leg) from the follower's after a reach.
class WaypointFollower {
 public:
  // Validates (validateWaypoints); std::invalid_argument naming retries_after_miss when < 0.
  WaypointFollower(const Eigen::Vector2d& start, const std::vector<Eigen::Vector2d>& waypoints, double reach_radius,
                   int retries_after_miss = 0);
  // One position of the nose; returns what happened to the waypoint in force. After the last
  // waypoint is reached or missed (with no retry left), done() and the index stays on the last one.
  // One event per call: a waypoint already within reach of where the previous one was handed over
  // is reported by the next call, which the caller makes with the same position (runPath,
  // fish_goal: until kNone).
  WaypointEvent update(const Eigen::Vector2d& nose);
  int index() const { return index_; }
  const Eigen::Vector2d& current() const { return waypoints_[index_]; }
  const std::vector<Eigen::Vector2d>& waypoints() const { return waypoints_; }
  // Where the leg to the waypoint in force starts (its finish line is perpendicular to it).
  const Eigen::Vector2d& legStart() const { return leg_start_; }
  bool done() const { return done_; }
  int reached() const { return reached_; }
  int retriesAfterMiss() const { return retries_after_miss_; }
  int retries() const { return retries_; }                 // of the waypoint in force, so far
  int totalRetries() const { return total_retries_; }

 private:
  std::vector<Eigen::Vector2d> waypoints_;
  double reach_radius_;
  int retries_after_miss_;
  Eigen::Vector2d leg_start_;
  int index_ = 0;
  int reached_ = 0;
  int retries_ = 0;
  int total_retries_ = 0;
  bool done_ = false;
};

}  // namespace asc_fish

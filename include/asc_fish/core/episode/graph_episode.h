#pragma once
// GraphEpisode: scores an episode from the states the fish reports one control tick at a time
// (the ROS graph: /fish/odom + /fish/joint_states), with the same Task and EpisodeMetricsRecorder
// the in-process Rollout uses. The caller gives each state's time since the reset. The energy is
// either measured (each state's `energy` is the simulator's per-physics-step integral, from
// /fish/energy: the episode's energy equals Rollout's) or, on a fish that reports no energy,
// integrated here from the reported efforts and velocities (trapezoid over the ticks): an estimate
// at the tick rate that misses the power's peaks between ticks, and 0 without efforts.
#include <Eigen/Core>

#include <optional>
#include <string>

#include "asc_fish/core/episode/episode_metrics.h"
#include "asc_fish/core/episode/tank_walls.h"
#include "asc_fish/core/sim/fish_types.h"
#include "asc_fish/core/episode/task.h"

namespace asc_fish {

class GraphEpisode {
 public:
  enum class Energy { kMeasured, kFromEfforts };
  explicit GraphEpisode(const TaskSpec& spec, Energy energy = Energy::kFromEfforts);  // validates

  // The first state of the episode (time since reset, usually 0). Starts over. With measured
  // energy, the episode's energy counts from this state's.
  void begin(const FishState& first);
  // The state at the end of a tick. Its time must be later than the previous state's; a state with
  // a time that is not (a repeated or late message) is ignored and returns false. Returns true when
  // the tick was scored; done() then says whether the episode is over.
  bool add(FishState state);
  // Ends the episode as diverged (e.g. the fish stopped reporting).
  void abort();
  // The tank: a scored tick whose nose is less than `margin` (m, >= 0) from a wall ends the episode
  // there (DoneReason::kLeftTank), scored as a miss is: the mean reward of its ticks so far, no
  // success. A controller that swims into a wall is a bad one, and a real fish must not hit it.
  // Throws std::invalid_argument for bad walls or margin. Kept over begin().
  void setWalls(const TankWalls& walls, double margin);
  // Which wall ended the episode and where the nose was ("the x_max wall (x = 5.5 m): nose at
  // (5.32, 0.01), 0.18 m from it, wall_margin 0.2 m"); empty unless it ended kLeftTank.
  const std::string& wallReason() const { return wall_reason_; }

  bool started() const { return started_; }
  bool done() const { return task_.done(); }
  int ticks() const { return ticks_; }
  const TaskStep& lastStep() const { return last_step_; }
  const Eigen::Vector2d& currentTarget() const { return task_.currentTarget(); }
  const Task& task() const { return task_; }
  EpisodeMetrics metrics() const { return recorder_.metrics(); }

 private:
  static double power(const FishState& s);

  Task task_;
  EpisodeMetricsRecorder recorder_;
  Energy energy_source_;
  double energy_at_begin_ = 0.0;
  FishState last_;
  TaskStep last_step_;
  bool started_ = false;
  int ticks_ = 0;
  std::optional<TankWalls> walls_;
  double wall_margin_ = 0.0;
  std::string wall_reason_;
};

}  // namespace asc_fish

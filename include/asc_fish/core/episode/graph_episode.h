#pragma once
// GraphEpisode: scores an episode from the states the fish reports one control tick at a time
// (the ROS graph: /fish/odom + /fish/joint_states), with the same Task and EpisodeMetricsRecorder
// the in-process Rollout uses. The caller gives each state's time since the reset. The energy is
// either measured (each state's `energy` is the simulator's per-physics-step integral, from
// /fish/energy: the episode's energy equals Rollout's) or, on a fish that reports no energy,
// integrated here from the reported efforts and velocities (trapezoid over the ticks): an estimate
// at the tick rate that misses the power's peaks between ticks, and 0 without efforts.
#include <Eigen/Core>

#include "asc_fish/core/episode/episode_metrics.h"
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
};

}  // namespace asc_fish

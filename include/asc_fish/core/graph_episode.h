#pragma once
// GraphEpisode: scores an episode from the states the fish reports one control tick at a time
// (the ROS graph: /fish/odom + /fish/joint_states), with the same Task and EpisodeMetricsRecorder
// the in-process Rollout uses. The caller gives each state's time since the reset; the energy is
// integrated here from the reported efforts and velocities (trapezoid over the ticks) because the
// graph does not carry the simulator's per-physics-step integral: a graph episode's energy is an
// estimate at the tick rate, and 0 on a fish whose servos report no effort.
#include <Eigen/Core>

#include "asc_fish/core/episode_metrics.h"
#include "asc_fish/core/fish_types.h"
#include "asc_fish/core/task.h"

namespace asc_fish {

class GraphEpisode {
 public:
  explicit GraphEpisode(const TaskSpec& spec);  // validates

  // The first state of the episode (time since reset, usually 0). Starts over.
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
  FishState last_;
  TaskStep last_step_;
  bool started_ = false;
  int ticks_ = 0;
};

}  // namespace asc_fish

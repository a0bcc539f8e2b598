#pragma once
// EpisodeMetrics: what one episode achieved, in the units of the paper's results.
//   progress_m     route length minus the route left at the end (Task::remainingRoute): for one
//                  target, how much closer to it the nose ended up
//   speed_mps      progress_m / duration_s, the mean speed towards the target
//   energy_j       servo energy over the episode (J, the integral of P)
//   energy_per_m   energy_j / progress_m (J per metre of progress; +inf when progress <= 0)
//   deviation_pct  |p_end - goal| / |goal - start| * 100 (goal: the last target)
//   distance_m     length of the nose's path (it includes the nose's sideways sway)
//   score          the mean of r (eq. 7) over the episode's ticks, what ES maximises. A mean rather
//                  than a sum: episodes end when the target is reached, and a sum would pay the fish
//                  for dawdling (more ticks of positive reward). The mean rewards speed towards the
//                  target up to the cap v_o and, at the cap, only saving power, as eq. 8 intends.
//   total_reward   the sum of r over the ticks (G)
#include <string>

#include "asc_fish/core/sim/fish_types.h"
#include "asc_fish/core/episode/task.h"

namespace asc_fish {

struct EpisodeMetrics {
  double score = 0.0;
  double total_reward = 0.0;
  double speed_mps = 0.0;
  double energy_j = 0.0;
  double energy_per_m = 0.0;
  double deviation_pct = 0.0;
  bool success = false;
  int steps = 0;
  double duration_s = 0.0;
  double progress_m = 0.0;
  double distance_m = 0.0;
  int waypoints_reached = 0;
  DoneReason reason = DoneReason::kNone;

  // One line for logs: "score=.. speed=.. m/s energy=.. J ...".
  std::string summary() const;
};

// Accumulates an episode tick by tick. The task must outlive the recorder.
class EpisodeMetricsRecorder {
 public:
  explicit EpisodeMetricsRecorder(const Task& task);
  // The state right after reset (the start of the episode).
  void reset(const FishState& initial);
  // The state at the end of a tick, and what task.update() said about it.
  void add(const FishState& state, const TaskStep& step);
  EpisodeMetrics metrics() const;

 private:
  const Task* task_;
  EpisodeMetrics m_;
  Eigen::Vector2d start_, last_;
  double start_time_ = 0.0, last_time_ = 0.0, last_energy_ = 0.0, start_energy_ = 0.0;
};

}  // namespace asc_fish

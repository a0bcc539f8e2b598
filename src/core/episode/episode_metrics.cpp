#include "asc_fish/core/episode/episode_metrics.h"

#include <cmath>
#include <cstdio>
#include <limits>

namespace asc_fish {

std::string EpisodeMetrics::summary() const {
  char buf[256];
  std::snprintf(buf, sizeof(buf),
                "score=%.4f speed=%.4f m/s energy=%.3f J (%.3f J/m) deviation=%.2f %% success=%d "
                "steps=%d t=%.2f s end=%s",
                score, speed_mps, energy_j, energy_per_m, deviation_pct, success ? 1 : 0, steps,
                duration_s, toString(reason));
  return buf;
}

EpisodeMetricsRecorder::EpisodeMetricsRecorder(const Task& task) : task_(&task) {
  reset(FishState{});
}

void EpisodeMetricsRecorder::reset(const FishState& initial) {
  m_ = EpisodeMetrics{};
  start_ = last_ = Eigen::Vector2d(initial.pose.x, initial.pose.y);
  start_time_ = last_time_ = initial.time;
  start_energy_ = last_energy_ = initial.energy;
}

void EpisodeMetricsRecorder::add(const FishState& state, const TaskStep& step) {
  ++m_.steps;
  m_.total_reward += step.reward.reward;
  if (step.waypoint_reached) ++m_.waypoints_reached;
  m_.reason = step.reason;
  m_.success = step.reason == DoneReason::kReachedTarget;
  if (step.reason == DoneReason::kDiverged) return;  // keep the last finite state
  const Eigen::Vector2d p(state.pose.x, state.pose.y);
  m_.distance_m += (p - last_).norm();
  last_ = p;
  last_time_ = state.time;
  last_energy_ = state.energy;
}

EpisodeMetrics EpisodeMetricsRecorder::metrics() const {
  EpisodeMetrics m = m_;
  const Task& task = *task_;
  m.score = m.steps > 0 ? m.total_reward / m.steps : 0.0;
  m.duration_s = last_time_ - start_time_;
  m.energy_j = last_energy_ - start_energy_;
  // The route left is measured from the task's current target (the goal once it is reached).
  m.progress_m = task.routeLength() - task.remainingRoute(last_);
  m.speed_mps = m.duration_s > 0.0 ? m.progress_m / m.duration_s : 0.0;
  m.energy_per_m = m.progress_m > 0.0 ? m.energy_j / m.progress_m : std::numeric_limits<double>::infinity();
  const Eigen::Vector2d start(task.spec().start.x, task.spec().start.y);
  m.deviation_pct = (last_ - task.finalTarget()).norm() / (task.finalTarget() - start).norm() * 100.0;
  return m;
}

}  // namespace asc_fish

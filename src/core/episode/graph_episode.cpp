#include "asc_fish/core/episode/graph_episode.h"

#include <cmath>

namespace asc_fish {

GraphEpisode::GraphEpisode(const TaskSpec& spec, Energy energy)
    : task_(spec), recorder_(task_), energy_source_(energy) {}

double GraphEpisode::power(const FishState& s) { return (s.tau.cwiseProduct(s.dq)).cwiseAbs().sum(); }

void GraphEpisode::begin(const FishState& first) {
  task_.reset();
  energy_at_begin_ = energy_source_ == Energy::kMeasured ? first.energy : 0.0;
  last_ = first;
  last_.energy = 0.0;
  recorder_.reset(last_);
  last_step_ = TaskStep{};
  started_ = true;
  ticks_ = 0;
}

bool GraphEpisode::add(FishState state) {
  if (!started_ || task_.done()) return false;
  const double dt = state.time - last_.time;
  if (!(dt > 0.0)) return false;
  if (energy_source_ == Energy::kMeasured) {
    state.energy -= energy_at_begin_;
  } else {
    state.energy = last_.energy + 0.5 * (power(last_) + power(state)) * dt;
  }
  // A non-finite state (a NaN from the tracker) ends the episode as diverged inside Task::update.
  last_step_ = task_.update(state, dt);
  recorder_.add(state, last_step_);
  if (std::isfinite(state.energy)) last_ = state;
  else last_.time = state.time;
  ++ticks_;
  return true;
}

void GraphEpisode::abort() {
  if (!started_ || task_.done()) return;
  last_step_ = task_.diverge();
  recorder_.add(last_, last_step_);
  ++ticks_;
}

}  // namespace asc_fish

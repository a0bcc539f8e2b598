#include "asc_fish/core/episode/graph_episode.h"

#include <cmath>
#include <stdexcept>

#include "asc_fish/core/util/to_text.h"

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
  wall_reason_.clear();
}

void GraphEpisode::setWalls(const TankWalls& walls, double margin) {
  walls.validate("tank");
  if (!(margin >= 0.0) || !std::isfinite(margin)) {
    throw std::invalid_argument("wall_margin = " + toText(margin) + " must be finite and >= 0 (m)");
  }
  walls_ = walls;
  wall_margin_ = margin;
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
  const Eigen::Vector2d nose(state.pose.x, state.pose.y);
  if (walls_ && !task_.done() && !walls_->contains(nose, wall_margin_)) {
    const std::string wall = walls_->nearestWall(nose);
    const double at = wall == "x_min"   ? walls_->x_min
                      : wall == "x_max" ? walls_->x_max
                      : wall == "y_min" ? walls_->y_min
                                        : walls_->y_max;
    wall_reason_ = "the " + wall + " wall (" + wall.substr(0, 1) + " = " + toText(at) + " m): nose at (" +
                   toText(nose.x(), 3) + ", " + toText(nose.y(), 3) + "), " + toText(walls_->clearance(nose), 3) +
                   " m from it, wall_margin " + toText(wall_margin_) + " m";
    last_step_ = task_.end(last_step_, DoneReason::kLeftTank);
  }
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

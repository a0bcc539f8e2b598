#pragma once
// Task: a swimming task (start pose, targets reached in turn, reach radius, time limit, reward) and
// its per-episode progress. Each control tick, update() scores the tick with the Reward against the
// current target, advances to the next target when the nose is within the reach radius, and says
// whether the episode is over and why.
// Every target also has a finish line: the line through it perpendicular to the leg that leads to it
// (from the start or the previous target). A nose that crosses it outside the reach radius has missed
// the target: the next target becomes current, and missing the last one ends the episode
// (kPassedTarget, not a success). Without it a near miss would swim on until the time limit and score
// far below a near hit, a cliff in the fitness that ES cannot climb.
#include <Eigen/Core>
#include <stdexcept>
#include <string>
#include <vector>

#include "asc_fish/core/sim/fish_types.h"
#include "asc_fish/core/episode/reward.h"

namespace YAML {
class Node;
}

namespace asc_fish {

// A task file that is missing a key or has a bad value; the message names the file and the key.
class TaskError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct TaskSpec {
  std::string name = "task";
  Pose2D start;
  std::vector<Eigen::Vector2d> targets;  // reached in turn; the last one is the goal
  double reach_radius = 0.15;            // m, nose to target
  double time_limit = 40.0;              // s
  RewardParams reward;
  // The shipped training config for this task (empty: none, the tools train config/train.yaml).
  // Written relative to the task file's folder; loadTaskSpec makes it absolute and checks it exists.
  // It names what trains the task, not how an episode runs: not in a run's fingerprint.
  std::string train_config;
  // Throws TaskError naming the field.
  void validate() const;
};

// YAML layout (all keys but `name`, `start.yaw` required; unknown keys are refused):
//   name: task1
//   start: {x: 0.0, y: 0.0, yaw: 0.0}   # m, m, rad
//   targets: [[4.0, 0.0]]               # one or more [x, y] (m)
//   reach_radius: 0.15                  # m
//   time_limit: 40.0                    # s
//   reward: {v_cap: 0.22, beta: 0.05}   # eq. 7-8
//   train_config: train_track_prior.yaml  # optional: the task's default training config (a .yaml file)
TaskSpec taskSpecFromYaml(const YAML::Node& node, const std::string& origin);
TaskSpec loadTaskSpec(const std::string& path);
std::string taskSpecToYaml(const TaskSpec& spec);

// kLeftTank: the fish would have left the tank (GraphEpisode::setWalls): ended, and scored as a miss.
enum class DoneReason { kNone, kReachedTarget, kPassedTarget, kTimeLimit, kDiverged, kLeftTank };
const char* toString(DoneReason reason);

struct TaskStep {
  RewardTerms reward;
  int target_index = 0;          // the target the tick was scored against
  bool waypoint_reached = false; // that target was reached in this tick
  bool waypoint_missed = false;  // its finish line was crossed outside the reach radius
  bool done = false;
  DoneReason reason = DoneReason::kNone;
};

class Task {
 public:
  explicit Task(const TaskSpec& spec);  // validates

  // Back to the first target.
  void reset();
  // `state` at the end of a tick of dt seconds (dt > 0). P for the reward is the mean power over the
  // tick, (state.energy - energy at the previous tick) / dt, energy being cumulative since reset; at
  // the first tick after reset() the previous energy is taken as 0. A non-finite state ends the
  // episode as diverged with zero reward. The time limit is on state.time (time since reset).
  TaskStep update(const FishState& state, double dt);
  // Ends the episode as diverged (e.g. the simulator reported an error).
  TaskStep diverge();
  // Ends the episode at the tick update() answered `step` for, for `reason` (kLeftTank: at a wall),
  // the tick's reward kept; returns step marked done. An episode already over keeps its own end.
  TaskStep end(TaskStep step, DoneReason reason);

  const TaskSpec& spec() const { return spec_; }
  const Eigen::Vector2d& currentTarget() const { return spec_.targets[index_]; }
  int currentIndex() const { return index_; }
  const Eigen::Vector2d& finalTarget() const { return spec_.targets.back(); }
  bool done() const { return reason_ != DoneReason::kNone; }
  DoneReason doneReason() const { return reason_; }

  // Length of the route start -> targets in turn (m).
  double routeLength() const;
  // Where the leg to target i starts: the start position or target i-1.
  Eigen::Vector2d legStart(int i) const;
  // What is left of the route from `p`, going to the current target then on along the route (m).
  double remainingRoute(const Eigen::Vector2d& p) const;

 private:
  TaskSpec spec_;
  Reward reward_;
  int index_ = 0;
  double last_energy_ = 0.0;
  DoneReason reason_ = DoneReason::kNone;
};

}  // namespace asc_fish

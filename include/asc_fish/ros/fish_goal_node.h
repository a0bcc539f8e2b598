#pragma once
// fish_goal: publishes the goal of a run, latched, on fish/target (geometry_msgs/PointStamped), from
// a task file (its last target) or from ~x/~y. It is C++ so that no node of run.launch or
// train.launch depends on which python3 comes first on PATH (a conda or pyenv shell).
// Before anything is published it checks ~required_files (the trained controller run.launch was asked
// to run): when one is missing it stops with one line naming it and ~missing_hint (the command that
// makes it), and, being required in run.launch, takes the graph down before the fish moves.
#include <geometry_msgs/PointStamped.h>
#include <ros/ros.h>

#include <string>
#include <vector>

namespace asc_fish {

struct FishGoalConfig {
  double x = 0.0, y = 0.0;  // m, world frame
  std::string frame_id = "world";
  std::vector<std::string> required_files;
  std::string missing_hint;
};

class FishGoalNode {
 public:
  FishGoalNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  void run() { ros::spin(); }

  // Throws ParameterError naming the parameter; std::runtime_error for a missing required file.
  static FishGoalConfig readConfig(const ros::NodeHandle& pnh);

 private:
  FishGoalConfig config_;
  ros::Publisher pub_;
};

}  // namespace asc_fish

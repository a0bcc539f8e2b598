#include "asc_fish/ros/fish_goal_node.h"

#include <cmath>
#include <fstream>

#include "asc_fish/core/episode/task.h"
#include "asc_fish/ros/param_reader.h"

namespace asc_fish {

FishGoalConfig FishGoalNode::readConfig(const ros::NodeHandle& pnh) {
  const ParamReader r(pnh);
  FishGoalConfig c;
  c.required_files = r.get<std::vector<std::string>>("required_files", {});
  c.missing_hint = r.get<std::string>("missing_hint", "");
  for (const std::string& f : c.required_files) {
    if (!std::ifstream(f).good()) {
      throw std::runtime_error(f + " does not exist" + (c.missing_hint.empty() ? "" : ": " + c.missing_hint));
    }
  }
  const std::string task = r.get<std::string>("task", "");
  const bool has_xy = pnh.hasParam("x") || pnh.hasParam("y");
  if (!task.empty() && has_xy) r.fail("task", "and ~x/~y are both set: give one goal");
  if (!task.empty()) {
    try {
      const Eigen::Vector2d goal = loadTaskSpec(task).targets.back();
      c.x = goal.x();
      c.y = goal.y();
    } catch (const std::exception& e) {
      r.fail("task", std::string("= '") + task + "': " + e.what());
    }
  } else if (has_xy) {
    c.x = r.inRange("x", 0.0, -1e6, 1e6);
    c.y = r.inRange("y", 0.0, -1e6, 1e6);
  } else {
    r.fail("task", "is not set (nor ~x and ~y): no goal to publish");
  }
  c.frame_id = r.get<std::string>("frame_id", c.frame_id);
  if (c.frame_id.empty()) r.fail("frame_id", "is empty");
  return c;
}

FishGoalNode::FishGoalNode(ros::NodeHandle nh, ros::NodeHandle pnh) : config_(readConfig(pnh)) {
  pub_ = nh.advertise<geometry_msgs::PointStamped>("fish/target", 1, true);
  geometry_msgs::PointStamped goal;
  goal.header.stamp = ros::Time::now();
  goal.header.frame_id = config_.frame_id;
  goal.point.x = config_.x;
  goal.point.y = config_.y;
  pub_.publish(goal);
  ROS_INFO("fish_goal: %s = (%.3f, %.3f) in %s", pub_.getTopic().c_str(), config_.x, config_.y,
           config_.frame_id.c_str());
}

}  // namespace asc_fish

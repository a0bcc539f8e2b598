#include "asc_fish/ros/fish_goal_node.h"

#include <std_msgs/Int32.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "asc_fish/core/episode/task.h"
#include "asc_fish/core/training/path_controller.h"
#include "asc_fish/ros/param_reader.h"

namespace asc_fish {
namespace {

std::vector<Eigen::Vector2d> pointList(const ros::NodeHandle& pnh, const ParamReader& r, const std::string& name) {
  XmlRpc::XmlRpcValue v;
  pnh.getParam(name, v);
  if (v.getType() != XmlRpc::XmlRpcValue::TypeArray) r.fail(name, "must be a list of [x, y]");
  std::vector<Eigen::Vector2d> out;
  for (int i = 0; i < v.size(); ++i) {
    XmlRpc::XmlRpcValue& p = v[i];
    if (p.getType() != XmlRpc::XmlRpcValue::TypeArray || p.size() != 2) {
      r.fail(name, "entry " + std::to_string(i) + " must be [x, y]");
    }
    Eigen::Vector2d q;
    for (int c = 0; c < 2; ++c) {
      if (p[c].getType() == XmlRpc::XmlRpcValue::TypeDouble) q(c) = static_cast<double>(p[c]);
      else if (p[c].getType() == XmlRpc::XmlRpcValue::TypeInt) q(c) = static_cast<int>(p[c]);
      else r.fail(name, "entry " + std::to_string(i) + " must be a pair of numbers");
    }
    out.push_back(q);
  }
  return out;
}

}  // namespace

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
  const std::string path_dir = r.get<std::string>("path_dir", "");
  const bool has_path = pnh.hasParam("path");
  const bool has_xy = pnh.hasParam("x") || pnh.hasParam("y");
  if (static_cast<int>(!task.empty()) + static_cast<int>(!path_dir.empty()) + has_path + has_xy > 1) {
    r.fail(!task.empty() ? "task" : "path_dir", "is set with another goal (~task, ~path_dir, ~path, ~x/~y): give one");
  }
  auto fromTask = [&](const TaskSpec& t) {
    c.x = t.start.x;
    c.y = t.start.y;
    c.waypoints = t.targets;
    c.reach_radius = t.reach_radius;
  };
  if (!task.empty()) {
    try {
      fromTask(loadTaskSpec(task));
    } catch (const std::exception& e) {
      r.fail("task", std::string("= '") + task + "': " + e.what());
    }
  } else if (!path_dir.empty()) {
    try {
      fromTask(loadPathController(path_dir).path);
    } catch (const std::exception& e) {
      r.fail("path_dir", std::string("= '") + path_dir + "': " + e.what());
    }
  } else if (has_path) {
    c.waypoints = pointList(pnh, r, "path");
    c.reach_radius = r.inRange("reach_radius", 0.2, 1e-6, 100.0);
    c.x = r.inRange("start_x", 0.0, -1e6, 1e6);
    c.y = r.inRange("start_y", 0.0, -1e6, 1e6);
  } else if (has_xy) {
    c.x = r.inRange("x", 0.0, -1e6, 1e6);
    c.y = r.inRange("y", 0.0, -1e6, 1e6);
  } else {
    r.fail("task", "is not set (nor ~path_dir, ~path, ~x and ~y): no goal to publish");
  }
  if (!c.waypoints.empty()) {
    try {
      validateWaypoints(Eigen::Vector2d(c.x, c.y), c.waypoints, c.reach_radius, "");
    } catch (const TaskError& e) {
      r.fail(has_path ? "path" : (task.empty() ? "path_dir" : "task"), e.what());
    }
  }
  c.retries = r.intInRange("retries", c.retries, 0, 10);
  c.frame_id = r.get<std::string>("frame_id", c.frame_id);
  if (c.frame_id.empty()) r.fail("frame_id", "is empty");
  r.refuseIfAny();
  return c;
}

FishGoalNode::FishGoalNode(ros::NodeHandle nh, ros::NodeHandle pnh) : config_(readConfig(pnh)) {
  pub_ = nh.advertise<geometry_msgs::PointStamped>("fish/target", 1, true);
  if (config_.waypoints.empty()) {
    publishGoal(config_.x, config_.y, -1);
    return;
  }
  index_pub_ = nh.advertise<std_msgs::Int32>("fish/waypoint_index", 1, true);
  follow(Eigen::Vector2d(config_.x, config_.y), config_.waypoints);
  odom_sub_ = nh.subscribe("fish/odom", 10, &FishGoalNode::onOdom, this);
  path_sub_ = nh.subscribe("fish/path", 1, &FishGoalNode::onPath, this);
}

void FishGoalNode::publishGoal(double x, double y, int index) {
  geometry_msgs::PointStamped goal;
  goal.header.stamp = ros::Time::now();
  goal.header.frame_id = config_.frame_id;
  goal.point.x = x;
  goal.point.y = y;
  pub_.publish(goal);
  if (index >= 0) {
    std_msgs::Int32 i;
    i.data = index;
    index_pub_.publish(i);
    ROS_INFO("fish_goal: waypoint %d of %zu in force: %s = (%.3f, %.3f) in %s", index, route_.size(),
             pub_.getTopic().c_str(), x, y, config_.frame_id.c_str());
  } else {
    ROS_INFO("fish_goal: %s = (%.3f, %.3f) in %s", pub_.getTopic().c_str(), x, y, config_.frame_id.c_str());
  }
}

void FishGoalNode::follow(const Eigen::Vector2d& start, const std::vector<Eigen::Vector2d>& waypoints) {
  follower_ = std::make_unique<WaypointFollower>(start, waypoints, config_.reach_radius, config_.retries);
  route_start_ = start;
  route_ = waypoints;
  publishGoal(route_[0].x(), route_[0].y(), 0);
}

void FishGoalNode::onOdom(const nav_msgs::Odometry::ConstPtr& msg) {
  const Eigen::Vector2d p(msg->pose.pose.position.x, msg->pose.pose.position.y);
  if (!p.allFinite()) {
    ROS_WARN_THROTTLE(5.0, "fish_goal: non-finite fish/odom dropped");
    return;
  }
  if (have_nose_ && msg->header.stamp < last_odom_) {
    ROS_INFO("fish_goal: time went back (a reset): the route starts again at waypoint 0");
    follow(route_start_, route_);
  }
  last_odom_ = msg->header.stamp;
  nose_ = p;
  have_nose_ = true;
  // Asked again with the same position until nothing happens, as runPath does: a waypoint within
  // reach of where the previous one was handed over is reached there.
  bool moved_on = false;
  for (;;) {
    const int before = follower_->index();
    const WaypointEvent e = follower_->update(p);
    if (e == WaypointEvent::kNone) break;
    const Eigen::Vector2d& w = route_[before];
    if (e == WaypointEvent::kRetry) {
      ROS_INFO("fish_goal: waypoint %d (%.3f, %.3f) missed at (%.3f, %.3f): swimming for it again (retry %d of %d)",
               before, w.x(), w.y(), p.x(), p.y(), follower_->retries(), follower_->retriesAfterMiss());
      continue;
    }
    ROS_INFO("fish_goal: waypoint %d (%.3f, %.3f) %s at (%.3f, %.3f)", before, w.x(), w.y(),
             e == WaypointEvent::kReached ? "reached" : "missed", p.x(), p.y());
    if (follower_->done()) {
      ROS_INFO("fish_goal: route done: %d of %zu waypoints reached (%d retries)", follower_->reached(), route_.size(),
               follower_->totalRetries());
      return;
    }
    moved_on = true;
  }
  if (moved_on) publishGoal(follower_->current().x(), follower_->current().y(), follower_->index());
}

void FishGoalNode::onPath(const nav_msgs::Path::ConstPtr& msg) {
  std::vector<Eigen::Vector2d> w;
  for (const auto& p : msg->poses) w.emplace_back(p.pose.position.x, p.pose.position.y);
  const Eigen::Vector2d start = have_nose_ ? nose_ : route_start_;
  try {
    validateWaypoints(start, w, config_.reach_radius, "fish/path refused: ");
  } catch (const TaskError& e) {
    ROS_ERROR("fish_goal: %s; the route in force stays", e.what());
    return;
  }
  ROS_INFO("fish_goal: a new route of %zu waypoints from fish/path", w.size());
  follow(start, w);
}

}  // namespace asc_fish

#include "asc_fish/ros/fish_goal_node.h"

#include <std_msgs/Bool.h>
#include <std_msgs/Int32.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "asc_fish/core/episode/tank_walls.h"
#include "asc_fish/core/episode/task.h"
#include "asc_fish/core/training/path_controller.h"
#include "asc_fish/core/util/to_text.h"
#include "asc_fish/ros/fish_state_msgs.h"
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

// "name rest" (a core refusal that starts with the parameter's name) as ParamReader's (name, why).
void rejectNamed(const ParamReader& r, const std::string& message) {
  const auto space = message.find(' ');
  r.reject(message.substr(0, space), space == std::string::npos ? "is invalid" : message.substr(space + 1));
}

// The route as a task, for TankWalls::whyTaskDoesNotFit: its start and every waypoint.
TaskSpec routeAsTask(const std::string& name, const Eigen::Vector2d& start, const std::vector<Eigen::Vector2d>& waypoints) {
  TaskSpec t;
  t.name = name;
  t.start.x = start.x();
  t.start.y = start.y();
  t.targets = waypoints.empty() ? std::vector<Eigen::Vector2d>{start} : waypoints;
  return t;
}

}  // namespace

FishGoalConfig FishGoalNode::readConfig(const ros::NodeHandle& pnh) {
  const ParamReader r(pnh);
  FishGoalConfig c;
  c.required_files = r.get<std::vector<std::string>>("required_files", {});
  c.missing_hint = r.get<std::string>("missing_hint", "");
  // What to do after the route and near a wall: read first, so that a typo there is named before a
  // missing controller file.
  try {
    c.guard.on_done = parseOnDone(r.get<std::string>("on_done", toString(c.guard.on_done)));
  } catch (const std::invalid_argument& e) {
    rejectNamed(r, e.what());
  }
  c.guard.hold_radius = r.inRange("hold_radius", c.guard.hold_radius, 1e-3, 100.0);
  c.guard.fence_margin = r.inRange("fence_margin", c.guard.fence_margin, 0.0, 100.0);
  c.guard.pose_timeout = r.inRange("pose_timeout", c.guard.pose_timeout, 0.01, 60.0);
  const std::string tank = r.get<std::string>("tank", "");
  c.guard.fenced = tank.find_first_not_of(" \t") != std::string::npos;
  try {
    if (c.guard.fenced) c.guard.fence = parseTankWalls(tank);
    c.guard.validate();
  } catch (const std::invalid_argument& e) {
    rejectNamed(r, e.what());
  }
  const std::string task = r.get<std::string>("task", "");
  const std::string path_dir = r.get<std::string>("path_dir", "");
  const bool has_path = pnh.hasParam("path");
  const bool has_xy = pnh.hasParam("x") || pnh.hasParam("y");
  if (static_cast<int>(!task.empty()) + static_cast<int>(!path_dir.empty()) + has_path + has_xy > 1) {
    r.fail(!task.empty() ? "task" : "path_dir", "is set with another goal (~task, ~path_dir, ~path, ~x/~y): give one");
  }
  std::string route_name = "the goal";
  auto fromTask = [&](const TaskSpec& t) {
    c.x = t.start.x;
    c.y = t.start.y;
    c.waypoints = t.targets;
    c.reach_radius = t.reach_radius;
    route_name = t.name;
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
    route_name = "~path";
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
  r.refuseIfAny();  // a bad tank has no rectangle to fit the route in
  if (c.guard.fenced) {
    const std::string why = c.guard.fence.whyTaskDoesNotFit(routeAsTask(route_name, Eigen::Vector2d(c.x, c.y), c.waypoints),
                                                            c.guard.fence_margin);
    if (!why.empty()) r.reject("tank", "= '" + tank + "': " + why);
  }
  c.retries = r.intInRange("retries", c.retries, 0, 10);
  c.frame_id = r.get<std::string>("frame_id", c.frame_id);
  if (c.frame_id.empty()) r.fail("frame_id", "is empty");
  r.refuseIfAny();
  for (const std::string& f : c.required_files) {
    if (!std::ifstream(f).good()) {
      throw std::runtime_error(f + " does not exist" + (c.missing_hint.empty() ? "" : ": " + c.missing_hint));
    }
  }
  return c;
}

FishGoalNode::FishGoalNode(ros::NodeHandle nh, ros::NodeHandle pnh) : config_(readConfig(pnh)), guard_(config_.guard) {
  pub_ = nh.advertise<geometry_msgs::PointStamped>("fish/target", 1, true);
  can_stop_ = config_.guard.on_done != OnDone::kContinue || config_.guard.fenced;
  if (can_stop_) {
    estop_pub_ = nh.advertise<std_msgs::Bool>("fish/estop", 1, true);
    diag_pub_ = nh.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);
    diag_timer_ = nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { publishDiagnostics(); });
    ROS_INFO("fish_goal: on_done %s%s", toString(config_.guard.on_done),
             config_.guard.fenced ? (", geofence: the tank '" + toText(config_.guard.fence) + "' with " +
                                     toText(config_.guard.fence_margin) + " m to each wall").c_str()
                                  : "");
  }
  if (config_.waypoints.empty()) {
    publishGoal(config_.x, config_.y, -1);
  } else {
    index_pub_ = nh.advertise<std_msgs::Int32>("fish/waypoint_index", 1, true);
    follow(Eigen::Vector2d(config_.x, config_.y), config_.waypoints);
    path_sub_ = nh.subscribe("fish/path", 1, &FishGoalNode::onPath, this);
  }
  // The fixed goal needs the nose only for the fence.
  if (!config_.waypoints.empty() || config_.guard.fenced) odom_sub_ = nh.subscribe("fish/odom", 10, &FishGoalNode::onOdom, this);
  // With a fence a fish without a fresh pose is stopped (wall time: the tracker's, or the paced
  // simulator's, messages stop in wall time).
  if (config_.guard.fenced) {
    last_pose_wall_ = ros::WallTime::now();
    pose_timer_ = nh.createWallTimer(ros::WallDuration(0.1), [this](const ros::WallTimerEvent&) {
      if (guard_.poseAge((ros::WallTime::now() - last_pose_wall_).toSec())) {
        ROS_ERROR("fish_goal: %s", guard_.message().c_str());
        publishDiagnostics();
      }
      syncEstop();
    });
  }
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
  if (guard_.state() != RunState::kFollowing) {
    guard_.restart();
    ROS_INFO("fish_goal: %s", guard_.message().c_str());
  }
  if (estop_sent_) publishEstop(false);
}

void FishGoalNode::onOdom(const nav_msgs::Odometry::ConstPtr& msg) {
  const Eigen::Vector2d p(msg->pose.pose.position.x, msg->pose.pose.position.y);
  if (!p.allFinite()) {
    ROS_WARN_THROTTLE(5.0, "fish_goal: non-finite fish/odom dropped");
    return;
  }
  if (have_nose_ && msg->header.stamp < last_odom_) {
    ROS_INFO("fish_goal: time went back (a reset): the route starts again at waypoint 0");
    if (follower_) {
      follow(route_start_, route_);
    } else {
      guard_.restart();
      if (estop_sent_) publishEstop(false);
    }
  }
  last_odom_ = msg->header.stamp;
  last_pose_wall_ = ros::WallTime::now();
  nose_ = p;
  have_nose_ = true;
  // Asked again with the same position until nothing happens, as runPath does: a waypoint within
  // reach of where the previous one was handed over is reached there.
  bool moved_on = false;
  while (follower_ && !follower_->done()) {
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
    } else {
      moved_on = true;
    }
  }
  if (moved_on) publishGoal(follower_->current().x(), follower_->current().y(), follower_->index());
  guard(p, yawOf(msg->pose.pose.orientation));
}

void FishGoalNode::guard(const Eigen::Vector2d& nose, double heading) {
  if (!can_stop_) return;
  const bool done = follower_ && follower_->done();
  const Eigen::Vector2d target = follower_ ? follower_->current() : Eigen::Vector2d(config_.x, config_.y);
  if (guard_.update(nose, heading, done, target)) {
    if (guard_.state() == RunState::kFenced) {
      ROS_ERROR("fish_goal: %s", guard_.message().c_str());
    } else {
      ROS_INFO("fish_goal: %s", guard_.message().c_str());
    }
    publishDiagnostics();
  }
  syncEstop();
}

void FishGoalNode::syncEstop() {
  // Sent again every second while stopped: a `false` from elsewhere releases it for a second at most.
  if (guard_.stopped() != estop_sent_ || (guard_.stopped() && ros::WallTime::now() - estop_stamp_ > ros::WallDuration(1.0))) {
    publishEstop(guard_.stopped());
  }
}

void FishGoalNode::publishEstop(bool stop) {
  std_msgs::Bool m;
  m.data = stop;
  estop_pub_.publish(m);
  estop_sent_ = stop;
  estop_stamp_ = ros::WallTime::now();
}

void FishGoalNode::publishDiagnostics() {
  diagnostic_msgs::DiagnosticArray arr;
  arr.header.stamp = ros::Time::now();
  diagnostic_msgs::DiagnosticStatus st;
  st.name = ros::this_node::getName();
  st.hardware_id = "fish";
  st.level = guard_.state() == RunState::kFenced ? diagnostic_msgs::DiagnosticStatus::ERROR
                                                 : diagnostic_msgs::DiagnosticStatus::OK;
  st.message = guard_.message().empty() ? toString(guard_.state()) : guard_.message();
  const auto add = [&st](const std::string& k, const std::string& v) {
    diagnostic_msgs::KeyValue kv;
    kv.key = k;
    kv.value = v;
    st.values.push_back(kv);
  };
  add("state", toString(guard_.state()));
  if (config_.guard.fenced) add("pose_lost", guard_.poseLost() ? "true" : "false");
  add("estop", estop_sent_ ? "true" : "false");
  add("on_done", toString(config_.guard.on_done));
  if (follower_) {
    add("waypoint", std::to_string(follower_->index()) + " of " + std::to_string(route_.size()));
    add("route_done", follower_->done() ? "true" : "false");
  }
  if (have_nose_) {
    add("distance_to_target", toText(guard_.distance()));
    add("target_bearing_deg", toText(guard_.bearing() * 180.0 / M_PI));
  }
  if (config_.guard.fenced) {
    add("tank", toText(config_.guard.fence));
    add("fence_margin", toText(config_.guard.fence_margin));
    if (have_nose_) add("clearance", toText(guard_.clearance()));
    add("wall", guard_.wall());
  }
  arr.status.push_back(st);
  diag_pub_.publish(arr);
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
  if (config_.guard.fenced) {
    const std::string why = config_.guard.fence.whyTaskDoesNotFit(routeAsTask("fish/path", start, w), config_.guard.fence_margin);
    if (!why.empty()) {
      ROS_ERROR("fish_goal: fish/path refused: %s; the route in force stays", why.c_str());
      return;
    }
  }
  ROS_INFO("fish_goal: a new route of %zu waypoints from fish/path", w.size());
  follow(start, w);
}

}  // namespace asc_fish

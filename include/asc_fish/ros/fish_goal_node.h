#pragma once
// fish_goal: publishes the goal of a run, latched, on fish/target (geometry_msgs/PointStamped). It is
// C++ so that no node of run.launch or train.launch depends on which python3 comes first on PATH (a
// conda or pyenv shell).
// The goal is a route of waypoints reached in turn, followed on fish/odom with the path's rule (core
// WaypointFollower, the one runPath hands over with: reached within the reach radius, or missed past
// the waypoint's finish line; a missed waypoint is swum for again up to ~retries times from where it
// was missed, then the next one is in force): the waypoint in force is fish/target, and its index is
// fish/waypoint_index (std_msgs/Int32, latched). A retry publishes nothing (the waypoint stays).
// The route comes from ~task (its targets, start and reach radius), ~path_dir (a path results folder's
// path.yaml), ~path (a list of [x, y] with ~reach_radius, from ~start_x/~start_y), or a
// nav_msgs/Path on fish/path (from the fish's current position; a bad one is refused naming the
// waypoint, and the route in force stays). ~x/~y publish one fixed goal. Time going back (a
// simulator reset) restarts the route at its first waypoint.
// Before anything is published it checks ~required_files (the trained controller run.launch was asked
// to run): when one is missing it stops with one line naming it and ~missing_hint (the command that
// makes it), and, being required in run.launch, takes the graph down before the fish moves.
// After the route and near a wall (core RunGuard, docs/run.md): ~on_done stop | hold | continue
// (default continue: an episode of graph_episode.launch ends at the target anyway; run.launch
// sets stop),
// ~hold_radius, and the geofence ~tank ("x_min x_max y_min y_max", empty: none) with
// ~fence_margin; with a tank, no fish/odom for ~pose_timeout (s, wall time) is a stop too. A stop is fish/estop (std_msgs/Bool, latched) true, sent again every second while
// it lasts (so a stray `false` from elsewhere cannot release it for long), false once when it ends
// (hold swimming back, a new route, a reset); nothing is published on fish/estop by a run that
// cannot stop (continue, no tank). A route whose start or waypoints are not inside the fence with
// the margin is refused (at start naming ~tank; on fish/path, the route in force stays).
// /diagnostics (status "fish_goal", every second and at each change): state, on_done, waypoint,
// distance to the target, and with a fence its clearance and the wall of a stop (level ERROR).
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PointStamped.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "asc_fish/core/episode/path.h"
#include "asc_fish/core/episode/run_guard.h"

namespace asc_fish {

struct FishGoalConfig {
  double x = 0.0, y = 0.0;  // m, world frame: the goal of ~x/~y, or the route's start
  std::vector<Eigen::Vector2d> waypoints;  // empty: the one goal (x, y)
  double reach_radius = 0.2;               // m
  // A missed waypoint's retries (~retries): evaluate_family --retries' default, with which the
  // shipped family reaches every random path.
  int retries = 1;
  std::string frame_id = "world";
  std::vector<std::string> required_files;
  std::string missing_hint;
  RunGuardConfig guard;  // on_done continue, no fence unless set
};

class FishGoalNode {
 public:
  FishGoalNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  void run() { ros::spin(); }

  // Throws ParameterError naming the parameter; std::runtime_error for a missing required file.
  static FishGoalConfig readConfig(const ros::NodeHandle& pnh);

 private:
  void onOdom(const nav_msgs::Odometry::ConstPtr& msg);
  void onPath(const nav_msgs::Path::ConstPtr& msg);
  void follow(const Eigen::Vector2d& start, const std::vector<Eigen::Vector2d>& waypoints);
  void publishGoal(double x, double y, int index);
  // Runs the guard on the nose and publishes what it decides (fish/estop, the log, /diagnostics).
  void guard(const Eigen::Vector2d& nose, double heading);
  void publishEstop(bool stop);
  void syncEstop();  // fish/estop as the guard decides, and again every second while stopped
  void publishDiagnostics();

  FishGoalConfig config_;
  ros::Publisher pub_, index_pub_, estop_pub_, diag_pub_;
  ros::WallTimer diag_timer_, pose_timer_;
  ros::WallTime last_pose_wall_;  // when the last fish/odom came
  RunGuard guard_;
  bool can_stop_ = false;      // on_done stop or hold, or a fence: fish/estop is advertised
  bool estop_sent_ = false;    // the last value sent on fish/estop
  ros::WallTime estop_stamp_;  // when it was sent
  ros::Subscriber odom_sub_, path_sub_;
  std::unique_ptr<WaypointFollower> follower_;
  Eigen::Vector2d route_start_ = Eigen::Vector2d::Zero();
  std::vector<Eigen::Vector2d> route_;
  bool have_nose_ = false;
  Eigen::Vector2d nose_ = Eigen::Vector2d::Zero();
  ros::Time last_odom_;
};

}  // namespace asc_fish

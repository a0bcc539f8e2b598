#pragma once
// tracker_odom: fish/odom (nav_msgs/Odometry) from an external tracker, which gives poses only.
// ~source:=pose subscribes fish/tracker_pose (geometry_msgs/PoseStamped, what vrpn_client_ros and
// the OptiTrack/Vicon bridges publish: remap their topic to it); ~source:=tf looks up
// ~tf_parent -> ~tf_child (an apriltag_ros tag frame, say) at ~tf_rate and takes each new transform's
// stamp. Either way the pose is of the marker (~marker_x/_y/_yaw: its pose in the head frame) and
// core PoseTracker makes the estimate: fish/odom in ~world_frame, child ~child_frame, the pose of
// the nose, the twist in the head frame, as the simulator fills it, each stamped with the stamp of
// the pose it is for (when that was taken, not when it arrived; ~delay behind the newest pose).
// While the estimate is invalid (before acquisition, after a dropout) nothing is published: nothing
// downstream moves the fish without a fresh pose.
// Every refused pose and every dropout is counted and named on /diagnostics and in the log.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/Pose.h>
#include <geometry_msgs/PoseStamped.h>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <deque>
#include <memory>
#include <string>

#include "asc_fish/core/tracking/pose_tracker.h"

namespace asc_fish {

struct TrackerOdomConfig {
  bool from_tf = false;  // ~source: pose | tf
  std::string tf_parent = "world";
  std::string tf_child;  // required with ~source:=tf
  double tf_rate = 50.0;  // Hz, lookups (a new transform is a pose; the same stamp again is not)
  std::string world_frame = "world";
  std::string child_frame = "fish/head";
  PoseTrackerOptions filter;
  double diagnostics_period = 1.0;  // s (wall clock)
};

class TrackerOdomNode {
 public:
  TrackerOdomNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  void run() { ros::spin(); }

  // Throws ParameterError naming every bad parameter.
  static TrackerOdomConfig readConfig(const ros::NodeHandle& pnh);

 private:
  void onPose(const geometry_msgs::PoseStamped::ConstPtr& msg);
  void onTf(const ros::WallTimerEvent&);
  void onExpire(const ros::WallTimerEvent&);
  void onDiagnostics(const ros::WallTimerEvent&);
  void handle(const ros::Time& stamp, const geometry_msgs::Pose& pose);
  // The clock went back (a restarted simulation or bag): the track and its stamps are forgotten.
  void checkClock();

  TrackerOdomConfig config_;
  PoseTracker tracker_;
  ros::NodeHandle nh_;
  ros::Publisher odom_pub_, diag_pub_;
  ros::Subscriber pose_sub_;
  ros::WallTimer tf_timer_, expire_timer_, diag_timer_;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  ros::Time last_tf_stamp_, last_now_, last_pose_stamp_;
  std::deque<ros::Time> recent_stamps_;
  std::size_t published_ = 0;
  std::string tf_error_;
};

}  // namespace asc_fish

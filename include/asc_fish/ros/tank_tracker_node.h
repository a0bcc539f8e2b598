#pragma once
// tank_tracker: the rehearsal tank's motion-capture system. It listens to the tank simulator's true
// odometry (truth/odom, remapped by the launch file) and publishes what a real tracker would:
// fish/tracker_pose (geometry_msgs/PoseStamped, the marker's pose, ~marker_x/_y/_yaw in the head
// frame) at its own ~rate, with ~position_noise and ~heading_noise, each sample stamped with the
// time it was taken and published ~latency later, and dropouts (~dropout_probability per sample,
// lasting ~dropout_burst). The sampling and noise are core TrackerEmulator's.
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>

#include <string>

#include "asc_fish/core/tracking/tracker_emulator.h"

namespace asc_fish {

struct TankTrackerConfig {
  TrackerEmulatorOptions emulator;
  std::string frame_id = "world";
};

class TankTrackerNode {
 public:
  TankTrackerNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  void run() { ros::spin(); }

  // Throws ParameterError naming every bad parameter.
  static TankTrackerConfig readConfig(const ros::NodeHandle& pnh);

 private:
  void onTruth(const nav_msgs::Odometry::ConstPtr& msg);
  void onTimer(const ros::WallTimerEvent&);
  void release(const ros::Time& now);
  // Stamps as seconds after a whole second of the first one: small doubles, exact to the nanosecond.
  double seconds(const ros::Time& t) const { return (t - origin_).toSec(); }

  TankTrackerConfig config_;
  TrackerEmulator emulator_;
  ros::Publisher pub_;
  ros::Subscriber sub_;
  ros::WallTimer timer_;
  bool have_origin_ = false;
  ros::Time origin_;
  std::size_t published_ = 0;
};

}  // namespace asc_fish

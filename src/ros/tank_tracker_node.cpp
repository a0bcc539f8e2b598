#include "asc_fish/ros/tank_tracker_node.h"

#include <geometry_msgs/PoseStamped.h>

#include <cmath>
#include <limits>

#include "asc_fish/ros/fish_state_msgs.h"
#include "asc_fish/ros/param_reader.h"

namespace asc_fish {

TankTrackerConfig TankTrackerNode::readConfig(const ros::NodeHandle& pnh) {
  const ParamReader r(pnh);
  TankTrackerConfig c;
  TrackerEmulatorOptions& e = c.emulator;
  e.rate = r.inRange("rate", e.rate, 0.1, 1000.0);
  e.position_noise = r.inRange("position_noise", e.position_noise, 0.0, 1.0);
  e.heading_noise = r.inRange("heading_noise", e.heading_noise, 0.0, M_PI);
  e.latency = r.inRange("latency", e.latency, 0.0, 10.0);
  // Below 1: a tracker that always drops out is no tracker.
  e.dropout_probability = r.inRange("dropout_probability", e.dropout_probability, 0.0, 0.99);
  e.dropout_burst = r.inRange("dropout_burst", e.dropout_burst, 0.0, 60.0);
  e.seed = static_cast<std::uint64_t>(r.intInRange("seed", 1, 0, std::numeric_limits<int>::max()));
  e.marker.x = r.inRange("marker_x", 0.0, -1.0, 1.0);
  e.marker.y = r.inRange("marker_y", 0.0, -1.0, 1.0);
  e.marker.yaw = r.inRange("marker_yaw", 0.0, -M_PI, M_PI);
  c.frame_id = r.get<std::string>("frame_id", c.frame_id);
  if (c.frame_id.empty()) r.reject("frame_id", "is empty");
  r.refuseIfAny();
  return c;
}

TankTrackerNode::TankTrackerNode(ros::NodeHandle nh, ros::NodeHandle pnh)
    : config_(readConfig(pnh)), emulator_(config_.emulator) {
  pub_ = nh.advertise<geometry_msgs::PoseStamped>("fish/tracker_pose", 20);
  sub_ = nh.subscribe("truth/odom", 20, &TankTrackerNode::onTruth, this);
  // Samples are released on each true state and by this timer, so a latency shorter than the
  // simulator's period is kept when the clock is the wall's; on sim time release waits for the clock.
  timer_ = nh.createWallTimer(ros::WallDuration(0.005), &TankTrackerNode::onTimer, this);
  const TrackerEmulatorOptions& e = config_.emulator;
  ROS_INFO("tank_tracker: %s at %.1f Hz from %s: noise %.4f m, %.4f rad, latency %.3f s, dropouts %.3f x %.2f s",
           pub_.getTopic().c_str(), e.rate, sub_.getTopic().c_str(), e.position_noise, e.heading_noise, e.latency,
           e.dropout_probability, e.dropout_burst);
}

void TankTrackerNode::onTruth(const nav_msgs::Odometry::ConstPtr& msg) {
  const auto& p = msg->pose.pose.position;
  const double yaw = yawOf(msg->pose.pose.orientation);
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(yaw)) {
    ROS_WARN_THROTTLE(5.0, "tank_tracker: non-finite %s dropped", sub_.getTopic().c_str());
    return;
  }
  if (!have_origin_) {
    origin_ = ros::Time(msg->header.stamp.sec, 0);
    have_origin_ = true;
  }
  emulator_.addTruth(seconds(msg->header.stamp), Pose2D{p.x, p.y, yaw});
  release(std::max(ros::Time::now(), msg->header.stamp));
}

void TankTrackerNode::onTimer(const ros::WallTimerEvent&) {
  if (have_origin_) release(ros::Time::now());
}

void TankTrackerNode::release(const ros::Time& now) {
  for (const StampedPose& s : emulator_.takeDue(seconds(now))) {
    geometry_msgs::PoseStamped msg;
    msg.header.stamp = origin_ + ros::Duration(s.stamp);
    msg.header.frame_id = config_.frame_id;
    msg.pose.position.x = s.marker.x;
    msg.pose.position.y = s.marker.y;
    msg.pose.orientation = quaternionOfYaw(s.marker.yaw);
    pub_.publish(msg);
    if (++published_ == 1) ROS_INFO("tank_tracker: first pose published");
  }
}

}  // namespace asc_fish

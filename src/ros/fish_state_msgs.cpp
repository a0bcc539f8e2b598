#include "asc_fish/ros/fish_state_msgs.h"

#include <array>
#include <cmath>

namespace asc_fish {

double yawOf(const geometry_msgs::Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

geometry_msgs::Quaternion quaternionOfYaw(double yaw) {
  geometry_msgs::Quaternion q;
  q.z = std::sin(0.5 * yaw);
  q.w = std::cos(0.5 * yaw);
  return q;
}

nav_msgs::Odometry odometryOf(const FishState& s, const ros::Time& stamp, const std::string& frame,
                              const std::string& child_frame) {
  nav_msgs::Odometry odom;
  odom.header.stamp = stamp;
  odom.header.frame_id = frame;
  odom.child_frame_id = child_frame;
  odom.pose.pose.position.x = s.pose.x;
  odom.pose.pose.position.y = s.pose.y;
  odom.pose.pose.orientation = quaternionOfYaw(s.pose.yaw);
  odom.twist.twist.linear.x = s.v_forward;
  odom.twist.twist.linear.y = s.v_lateral;
  odom.twist.twist.angular.z = s.yaw_rate;
  return odom;
}

void readOdometry(const nav_msgs::Odometry& odom, FishState* s) {
  const auto& p = odom.pose.pose.position;
  const auto& v = odom.twist.twist.linear;
  const double yaw = yawOf(odom.pose.pose.orientation);
  s->pose = {p.x, p.y, yaw};
  s->v_forward = v.x;
  s->v_lateral = v.y;
  s->yaw_rate = odom.twist.twist.angular.z;
  s->vx_world = std::cos(yaw) * v.x - std::sin(yaw) * v.y;
  s->vy_world = std::sin(yaw) * v.x + std::cos(yaw) * v.y;
}

std::string readJointState(const sensor_msgs::JointState& js, FishState* s) {
  const std::size_t n = js.name.size();
  if (js.position.size() != n || js.velocity.size() != n || (!js.effort.empty() && js.effort.size() != n)) {
    return "has mismatched array sizes";
  }
  JointVector q, dq, tau = JointVector::Zero();
  std::array<bool, kNumJoints> seen{};
  for (std::size_t i = 0; i < n; ++i) {
    for (int j = 0; j < kNumJoints; ++j) {
      if (js.name[i] != jointNames()[j]) continue;
      q[j] = js.position[i];
      dq[j] = js.velocity[i];
      if (!js.effort.empty()) tau[j] = js.effort[i];
      seen[j] = true;
    }
  }
  for (int j = 0; j < kNumJoints; ++j) {
    if (!seen[j]) return "lacks " + jointNames()[j];
  }
  s->q = q;
  s->dq = dq;
  s->tau = tau;
  return "";
}

}  // namespace asc_fish

#pragma once
// The fish's state as fish/odom and fish/joint_states carry it, read into the core's FishState:
// one translation for the nodes that listen to the fish (sac_compensator, trainer, cpg_global).
// What to do with a bad message (drop it, pass non-finite values on) stays the node's choice.
#include <geometry_msgs/Quaternion.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/JointState.h>

#include <string>

#include "asc_fish/core/sim/fish_types.h"

namespace asc_fish {

// The yaw (rad) of an orientation whose roll and pitch are zero, as the fish's always are.
double yawOf(const geometry_msgs::Quaternion& q);
// The rotation by yaw about z.
geometry_msgs::Quaternion quaternionOfYaw(double yaw);

// s's pose, its body-frame velocities and yaw rate (nav_msgs/Odometry's twist is in the child frame
// fish/head: x forward, y left) and the world-frame velocity from them. The rest of s is kept.
void readOdometry(const nav_msgs::Odometry& odom, FishState* s);
// The inverse of readOdometry: fish/odom as the simulator fills it (pose of the head frame in
// `frame`, twist in `child_frame`), stamped `stamp`.
nav_msgs::Odometry odometryOf(const FishState& s, const ros::Time& stamp, const std::string& frame,
                              const std::string& child_frame);

// s's q, dq and tau (0 when the message has no efforts), each joint found by its name. Returns ""
// or, leaving s as it was, what is wrong: "has mismatched array sizes" or "lacks joint3".
std::string readJointState(const sensor_msgs::JointState& js, FishState* s);

}  // namespace asc_fish

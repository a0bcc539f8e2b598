#pragma once
// Types shared by every core piece: the fish has four yaw joints, joint1 (head side) .. joint4 (tail).
#include <Eigen/Core>
#include <array>
#include <string>

namespace asc_fish {

constexpr int kNumJoints = 4;
using JointVector = Eigen::Matrix<double, kNumJoints, 1>;

// Names on every command and joint-state message, in this order.
inline const std::array<std::string, kNumJoints>& jointNames() {
  static const std::array<std::string, kNumJoints> names{"joint1", "joint2", "joint3", "joint4"};
  return names;
}

// Joint limit of the fish's servos (+-50 deg), radians.
constexpr double kJointLimit = 50.0 * 3.14159265358979323846 / 180.0;

// A planar pose: position of the head frame origin (the nose) in the world, and its heading.
struct Pose2D {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
};

// What the fish's sensors (or the tracker) report at one instant.
struct FishState {
  double time = 0.0;          // s since reset
  Pose2D pose;                // head frame in the world
  double vx_world = 0.0;      // velocity of the head frame origin, world frame (m/s)
  double vy_world = 0.0;
  double yaw_rate = 0.0;      // rad/s
  double v_forward = 0.0;     // head velocity along the heading (m/s)
  double v_lateral = 0.0;     // head velocity left of the heading (m/s)
  JointVector q = JointVector::Zero();    // joint angles (rad)
  JointVector dq = JointVector::Zero();   // joint velocities (rad/s)
  JointVector tau = JointVector::Zero();  // actuator torques (N m)
  double energy = 0.0;        // J since reset: integral of sum_j |tau_j * dq_j|
};

}  // namespace asc_fish

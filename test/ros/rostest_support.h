#pragma once
// What a node's rostest needs besides the node: its main (GoogleTest and ROS initialised, a node
// handle held for the whole run: the last one destroyed would shut ROS down between tests; and, when
// the tests wait on callbacks without spinning themselves, `spinner_threads` threads spinning the
// global queue) and a wait for what those threads receive.
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <functional>

namespace asc_fish {
namespace test {

inline int rostestMain(int argc, char** argv, const char* name, int spinner_threads = 0) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, name);
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(spinner_threads > 0 ? spinner_threads : 1);
  if (spinner_threads > 0) spinner.start();
  return RUN_ALL_TESTS();
}

// Waits (wall clock) until `done`, the spinner threads delivering the messages.
inline bool waitFor(const std::function<bool()>& done, double wall_seconds) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(wall_seconds);
  while (ros::ok() && ros::WallTime::now() < end) {
    if (done()) return true;
    ros::WallDuration(0.01).sleep();
  }
  return done();
}

}  // namespace test
}  // namespace asc_fish

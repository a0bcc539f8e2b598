#pragma once
// Waiting for a controller file that is not there yet. run.launch starts the controllers beside
// fish_goal, which checks the same files and, when one is missing, stops the graph with one line
// that says how to make it; the controllers wait (~file_wait seconds) instead of racing it to the
// console with an error of their own.
#include <ros/ros.h>

#include <fstream>
#include <string>

namespace asc_fish {

// True once `path` can be opened, polling for at most `timeout` wall seconds (0: look once).
inline bool waitForFile(const std::string& path, double timeout) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout);
  while (!std::ifstream(path).good()) {
    if (ros::WallTime::now() >= end || !ros::ok()) return false;
    ros::WallDuration(0.05).sleep();
  }
  return true;
}

}  // namespace asc_fish

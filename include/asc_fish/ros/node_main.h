#pragma once
// The main of every asc_fish node: construct the node class (which reads and validates its
// parameters and throws on a bad one), run it, and turn an exception into a fatal message and exit 1.
#include <ros/ros.h>

#include <exception>

namespace asc_fish {

template <class Node>
int runNode(int argc, char** argv, const char* name) {
  ros::init(argc, argv, name);
  // The handles outlive the node: destroying the last one shuts ROS (and its logging) down.
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  try {
    Node node(nh, pnh);
    node.run();
  } catch (const std::exception& e) {
    ROS_FATAL("%s: %s", ros::this_node::getName().c_str(), e.what());
    return 1;
  }
  return 0;
}

}  // namespace asc_fish

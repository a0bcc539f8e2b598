// cpg_global: the global module (Hopf CPG) on the ROS graph. See include/asc_fish/ros/cpg_global_node.h.
#include <ros/ros.h>

#include <iostream>

#include "asc_fish/ros/cpg_global_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "cpg_global");
  try {
    asc_fish::CpgGlobalNode node{ros::NodeHandle(), ros::NodeHandle("~")};
    ros::spin();
  } catch (const std::exception& e) {
    // Also on stderr: a node that refuses to start must say why even where rosconsole prints nothing.
    ROS_FATAL("cpg_global: %s", e.what());
    std::cerr << "cpg_global: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}

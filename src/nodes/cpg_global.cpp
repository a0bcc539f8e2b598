// cpg_global: the global module (Hopf CPG) on the ROS graph. See include/asc_fish/ros/cpg_global_node.h.
#include <ros/ros.h>

#include "asc_fish/ros/cpg_global_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "cpg_global");
  // The handles outlive the node: destroying the last one while unwinding would shut ROS (and its
  // logging) down before ROS_FATAL could say why the node refused to start.
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  try {
    asc_fish::CpgGlobalNode node{nh, pnh};
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("cpg_global: %s", e.what());
    return 1;
  }
  return 0;
}

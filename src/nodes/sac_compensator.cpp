// sac_compensator: the local compensation module (SAC or DDPG) on the ROS graph.
#include <ros/ros.h>

#include "asc_fish/ros/sac_compensator_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "sac_compensator");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  try {
    asc_fish::SacCompensatorNode node(nh, pnh);
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("sac_compensator: %s", e.what());
    return 1;
  }
  return 0;
}

// servo_mux: sums the CPG command and the compensation and guards what reaches the servos.
#include <ros/ros.h>

#include "asc_fish/ros/servo_mux_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "servo_mux");
  asc_fish::ServoMuxNode node(ros::NodeHandle(), ros::NodeHandle("~"));
  if (!node.init()) return 1;
  ros::spin();
  return 0;
}

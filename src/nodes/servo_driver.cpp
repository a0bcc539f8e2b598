// servo_driver: the fish's servos through a Pololu Maestro, behind the same topics as the simulator.
#include <ros/ros.h>

#include "asc_fish/ros/servo_driver_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "servo_driver");
  asc_fish::ServoDriverNode node(ros::NodeHandle(), ros::NodeHandle("~"));
  if (!node.init()) return 1;
  ros::spin();
  return 0;
}

// servo_driver: the fish's servos through a Pololu Maestro, behind the same topics as the simulator.
#include "asc_fish/ros/servo_driver_node.h"
#include "asc_fish/ros/node_main.h"

int main(int argc, char** argv) { return asc_fish::runNode<asc_fish::ServoDriverNode>(argc, argv, "servo_driver"); }

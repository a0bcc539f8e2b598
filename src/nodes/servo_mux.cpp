// servo_mux: sums the CPG command and the compensation and guards what reaches the servos.
#include "asc_fish/ros/servo_mux_node.h"
#include "asc_fish/ros/node_main.h"

int main(int argc, char** argv) { return asc_fish::runNode<asc_fish::ServoMuxNode>(argc, argv, "servo_mux"); }

// sac_compensator: the local compensation module (SAC or DDPG) on the ROS graph.
#include "asc_fish/ros/sac_compensator_node.h"
#include "asc_fish/ros/node_main.h"

int main(int argc, char** argv) { return asc_fish::runNode<asc_fish::SacCompensatorNode>(argc, argv, "sac_compensator"); }

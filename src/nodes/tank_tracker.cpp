#include "asc_fish/ros/node_main.h"
#include "asc_fish/ros/tank_tracker_node.h"

int main(int argc, char** argv) { return asc_fish::runNode<asc_fish::TankTrackerNode>(argc, argv, "tank_tracker"); }

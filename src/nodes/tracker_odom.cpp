#include "asc_fish/ros/node_main.h"
#include "asc_fish/ros/tracker_odom_node.h"

int main(int argc, char** argv) { return asc_fish::runNode<asc_fish::TrackerOdomNode>(argc, argv, "tracker_odom"); }

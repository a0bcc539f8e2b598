#include "asc_fish/ros/launch_check_node.h"
#include "asc_fish/ros/node_main.h"

int main(int argc, char** argv) { return asc_fish::runNode<asc_fish::LaunchCheckNode>(argc, argv, "launch_check"); }

// cpg_global: the global module (Hopf CPG) on the ROS graph. See include/asc_fish/ros/cpg_global_node.h.
#include "asc_fish/ros/cpg_global_node.h"
#include "asc_fish/ros/node_main.h"

int main(int argc, char** argv) { return asc_fish::runNode<asc_fish::CpgGlobalNode>(argc, argv, "cpg_global"); }

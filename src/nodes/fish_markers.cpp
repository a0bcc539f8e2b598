#include "asc_fish/ros/fish_markers_node.h"
#include "asc_fish/ros/node_main.h"

int main(int argc, char** argv) { return asc_fish::runNode<asc_fish::FishMarkersNode>(argc, argv, "fish_markers"); }

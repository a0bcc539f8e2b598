#include "asc_fish/ros/fish_goal_node.h"
#include "asc_fish/ros/node_main.h"

int main(int argc, char** argv) { return asc_fish::runNode<asc_fish::FishGoalNode>(argc, argv, "fish_goal"); }

#include "asc_fish/ros/mujoco_fish_sim_node.h"
#include "asc_fish/ros/node_main.h"

int main(int argc, char** argv) {
  return asc_fish::runNode<asc_fish::MujocoFishSimNode>(argc, argv, "mujoco_fish_sim");
}

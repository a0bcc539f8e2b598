// trainer: ASC training (inproc or graph backend). See include/asc_fish/ros/trainer_node.h, docs/trainer.md.
#include "asc_fish/ros/node_main.h"
#include "asc_fish/ros/trainer_node.h"

int main(int argc, char** argv) { return asc_fish::runNode<asc_fish::TrainerNode>(argc, argv, "trainer"); }

#pragma once
// launch_check: refuses a roslaunch call that passes an argument the top-level launch file does not
// declare (roslaunch itself ignores it silently: a misspelt `parms_file:=` would drive a real fish
// with the default controller). Started first and required by run.launch and train.launch, it reads
// the command line of roslaunch (its parent process, /proc/PPID/cmdline) and the launch file's <arg>
// tags; an unknown argument stops it with one line naming it, and the graph with it. When the file
// was included from another launch file there is nothing to check: roslaunch checks include args.
// ~require_one_of: when set (run.launch with driver:=maestro), at least one of these arguments must
// be given explicitly, so that a real fish never runs a controller nobody chose.
#include <ros/ros.h>

#include <string>
#include <vector>

namespace asc_fish {

class LaunchCheckNode {
 public:
  LaunchCheckNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  void run() { ros::spin(); }
};

// The NUL-separated command line of process `pid` (empty when it cannot be read).
std::vector<std::string> processCommandLine(int pid);

}  // namespace asc_fish

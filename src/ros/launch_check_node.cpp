#include "asc_fish/ros/launch_check_node.h"

#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "asc_fish/core/util/launch_args.h"
#include "asc_fish/ros/param_reader.h"

namespace asc_fish {
namespace {

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

}  // namespace

std::vector<std::string> processCommandLine(int pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/cmdline", std::ios::binary);
  std::vector<std::string> argv;
  std::string token;
  while (std::getline(f, token, '\0')) argv.push_back(token);
  return argv;
}

LaunchCheckNode::LaunchCheckNode(ros::NodeHandle, ros::NodeHandle pnh) {
  const ParamReader r(pnh);
  const std::string path = r.required<std::string>("launch_file");
  const std::vector<std::string> one_of = r.get<std::vector<std::string>>("require_one_of", {});
  const std::string why = r.get<std::string>("require_one_of_reason", "");
  const double refuse_after = r.inRange("refuse_after", 2.0, 0.0, 30.0);
  std::ifstream f(path);
  if (!f) r.reject("launch_file", "= '" + path + "' cannot be read");
  r.refuseIfAny();
  std::stringstream text;
  text << f.rdbuf();
  const std::string name = path.substr(path.find_last_of('/') + 1);
  const LaunchCall call = parseLaunchCall(processCommandLine(::getppid()), name);
  if (!call.found) {
    ROS_DEBUG("launch_check: %s was not the launch file on roslaunch's command line: not checked", name.c_str());
    return;
  }
  const std::vector<std::string> declared = declaredLaunchArgs(text.str());
  const std::vector<std::string> unknown = unknownLaunchArgs(call, declared);
  std::string refusal;
  if (!unknown.empty()) {
    refusal = name + " has no argument '" + unknown.front() + "' (roslaunch would ignore it); its arguments: " +
              joined(declared);
  } else if (!one_of.empty() && std::none_of(one_of.begin(), one_of.end(), [&](const std::string& a) {
               return std::find(call.names.begin(), call.names.end(), a) != call.names.end();
             })) {
    refusal = name + ": " + (why.empty() ? "give one of" : why + ": give one of") + " " + joined(one_of) +
              " explicitly";
  }
  if (!refusal.empty()) {
    // roslaunch starts the file's other nodes after this one; a required node that dies while it
    // is still starting them makes roslaunch's own shutdown hang (RLException "cannot add process
    // after process monitor has been shut down"). So the refusal waits until they are started.
    ros::WallDuration(refuse_after).sleep();
    throw std::invalid_argument(refusal);
  }
  ROS_DEBUG("launch_check: %s: %zu arguments, all declared", name.c_str(), call.names.size());
}

}  // namespace asc_fish

// launch_check: refuses a roslaunch call that passes an argument the top-level launch file does not
// declare (roslaunch itself ignores it silently: a misspelt `parms_file:=` would drive a real fish
// with the default controller, and a misspelt `controler:=hand` would be told "no trained
// controller" by fish_goal, the wrong cause). It runs while roslaunch reads the launch file, as the
// command of a <param> at the top of every top-level launch file:
//   <param name="launch_check/run" command="$(find asc_fish)/launch_check --launch-file $(dirname)/run.launch"/>
// so its refusal is the only one: roslaunch stops reading the file (the command's exit status is not
// 0) before any node is started. It reads roslaunch's command line (its parent process,
// /proc/PPID/cmdline) and the file's <arg> tags. `$(find asc_fish)/launch_check` is roslaunch's way
// to the package's built executable (catkin's libexec folder, as xacro's command is found); rosrun
// would search the source tree first (2.5 s with the workspace inside it). When the file was
// included from another launch file it is not on the command line and there is nothing to check:
// roslaunch checks include args.
// --require-one-of a,b,c (run.launch with driver:=maestro): at least one of these arguments must be
// given explicitly, so that a real fish never runs a controller nobody chose (--reason says why).
// stdout (the parameter's value): what was checked. A refusal: one line on stderr, exit status 1.
#include <unistd.h>

#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "asc_fish/core/util/launch_args.h"
#include "asc_fish/core/util/tool_args.h"

using namespace asc_fish;

namespace {

const char* kUsage =
    "usage: launch_check --launch-file FILE [--require-one-of A,B,...] [--reason TEXT]\n"
    "  run by roslaunch as a <param command=...> of FILE: refuses (stderr, exit 1) an argument on\n"
    "  roslaunch's command line that FILE does not declare, or none of --require-one-of given";

std::vector<std::string> commandLine(int pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/cmdline", std::ios::binary);
  std::vector<std::string> argv;
  std::string token;
  while (std::getline(f, token, '\0')) argv.push_back(token);
  return argv;
}

}  // namespace

int main(int argc, char** argv) {
  std::string path, one_of, reason;
  ToolArgs args("launch_check", kUsage);
  args.texts({{"--launch-file", &path}, {"--require-one-of", &one_of}, {"--reason", &reason}});
  args.parse(argc, argv);
  if (path.empty()) args.fail("--launch-file FILE is required");
  std::ifstream f(path);
  if (!f) args.fail("--launch-file '" + path + "' cannot be read");
  std::stringstream text;
  text << f.rdbuf();
  const std::string name = path.substr(path.find_last_of('/') + 1);
  const LaunchCall call = parseLaunchCall(commandLine(static_cast<int>(::getppid())), name);
  const std::string refusal = launchCallRefusal(call, name, text.str(), splitList(one_of), reason);
  if (!refusal.empty()) {
    std::cerr << "[launch_check] " << refusal << std::endl;
    return 1;
  }
  std::cout << (call.found ? name + ": " + std::to_string(call.names.size()) + " arguments, all declared"
                           : name + " was included: its arguments are roslaunch's to check");
  return 0;
}

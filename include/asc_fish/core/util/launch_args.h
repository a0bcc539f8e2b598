#pragma once
// Which command-line arguments of a roslaunch call a launch file does not declare. roslaunch
// silently ignores an argument that no <arg> of the top-level file declares, so a misspelt
// `parms_file:=...` would drive a real fish with the default controller; the launch_check node
// refuses it with this. Pure text in, names out (the node reads /proc and the file).
#include <string>
#include <vector>

namespace asc_fish {

// Names of the <arg name="..."> tags of a launch file's text (comments skipped), in file order.
std::vector<std::string> declaredLaunchArgs(const std::string& launch_xml);

struct LaunchCall {
  bool found = false;                // the launch file (by file name) is on the command line
  std::vector<std::string> names;    // the `name:=value` arguments after it (no _private or __special)
  std::vector<std::string> values;
};
// Finds `launch_file_name` (e.g. "run.launch", matched on the file name of each token) among the
// tokens of a roslaunch command line and collects the arguments that follow it.
LaunchCall parseLaunchCall(const std::vector<std::string>& argv, const std::string& launch_file_name);

// The names in `call` that `declared` lacks, in command-line order.
std::vector<std::string> unknownLaunchArgs(const LaunchCall& call, const std::vector<std::string>& declared);

}  // namespace asc_fish

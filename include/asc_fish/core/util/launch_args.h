#pragma once
// Which command-line arguments of a roslaunch call a launch file does not declare. roslaunch
// silently ignores an argument that no <arg> of the top-level file declares, so a misspelt
// `parms_file:=...` would drive a real fish with the default controller; the launch_check command
// refuses it with this while roslaunch reads the file. Pure text in, names out (the command reads
// /proc and the file).
#include <string>
#include <vector>

namespace asc_fish {

// Names of the <arg name="..."> tags of a launch file's text (comments skipped), in file order.
std::vector<std::string> declaredLaunchArgs(const std::string& launch_xml);
// Those a command line may set: without a value= (roslaunch refuses to override one).
std::vector<std::string> settableLaunchArgs(const std::string& launch_xml);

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

// Why the call of launch file `name` (text `launch_xml`) is refused, empty when it is not (and when
// the call was not found: an included file, whose arguments roslaunch checks itself). First an
// undeclared argument, named with the nearest declared one (at most two letters off) and the
// arguments a command line may set; then, when `require_one_of` is not empty, none of those given
// explicitly ("<name>: <reason>: give one of a, b explicitly").
std::string launchCallRefusal(const LaunchCall& call, const std::string& name, const std::string& launch_xml,
                              const std::vector<std::string>& require_one_of, const std::string& reason);

}  // namespace asc_fish

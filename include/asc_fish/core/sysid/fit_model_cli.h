#pragma once
// The fit_model command line, ROS-free: parses the flags, reads recordings through the reader it
// is given (the ROS side passes a rosbag reader), cleans and fits them, evaluates held-out
// recordings, and writes the fitted model XML and the report. `fit_model --help` lists the flags.
#include <functional>
#include <iosfwd>
#include <string>

#include "asc_fish/core/sysid/recording.h"

namespace asc_fish {

struct RecordingTopics {
  std::string command = "/fish/servo_command";
  std::string pose = "/fish/odom";
  std::string joints = "/fish/joint_states";
};

using RecordingReader = std::function<Recording(const std::string& path, const RecordingTopics& topics)>;

// Returns the process exit code: 0 done, 1 a failure (the message names the file, topic or key),
// 2 a usage error.
int fitModelMain(int argc, const char* const* argv, const RecordingReader& reader, std::ostream& out,
                 std::ostream& err);

}  // namespace asc_fish

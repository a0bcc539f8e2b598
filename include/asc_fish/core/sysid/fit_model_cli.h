#pragma once
// The fit_model command line, ROS-free: parses the flags, reads recordings through the reader it
// is given (the ROS side passes a rosbag reader), cleans and fits them, evaluates held-out
// recordings, and writes the fitted model XML and the report. `fit_model --help` lists the flags.
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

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
// The --delays and --horizons lists of fit_model and sysid_synthetic ("0,1,2"; "5,10" or "none"):
// "" when read into *out, else the refusal naming the flag and the bad item.
std::string readDelayList(const std::string& list, std::vector<int>* out);
std::string readHorizonList(const std::string& list, std::vector<double>* out);

int fitModelMain(int argc, const char* const* argv, const RecordingReader& reader, std::ostream& out,
                 std::ostream& err);

}  // namespace asc_fish

#pragma once
// Reading a fish's rosbag into a Recording (core/recording.h) for system identification, and
// writing one (simulated recordings for the demo and the tests, in the topics record.launch
// records). Commands may be asc_fish/JointCommand (what servo_mux sends) or sensor_msgs/JointState
// (its position field); poses are nav_msgs/Odometry (the tracker, or the simulator's fish/odom).
// Times are the messages' header stamps (the bag's receive time when a stamp is zero).
#include <string>

#include "asc_fish/core/sysid/recording.h"

namespace asc_fish {

struct BagTopics {
  std::string command = "/fish/servo_command";
  std::string pose = "/fish/odom";
  std::string joints = "/fish/joint_states";  // optional when reading
};

// Throws RecordingError naming the bag and the topic: a missing file, a topic absent from the bag
// (listing the topics it has), an unexpected message type, or a malformed command (with its time).
Recording readBagRecording(const std::string& path, const BagTopics& topics);

// Writes rec with stamps rec's times + time_offset (a bag cannot hold time 0). Throws
// RecordingError naming the path when it cannot be written.
void writeBagRecording(const Recording& rec, const std::string& path, const BagTopics& topics,
                       double time_offset = 1.0);

}  // namespace asc_fish

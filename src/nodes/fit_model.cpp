// fit_model: fits the fish model to rosbags of a fish swimming (docs/system_identification.md).
// The work is in core (fit_model_cli.h); this main only gives it the rosbag reader.
#include <ros/time.h>

#include <iostream>

#include "asc_fish/core/sysid/fit_model_cli.h"
#include "asc_fish/ros/bag_recording.h"

int main(int argc, char** argv) {
  ros::Time::init();
  const auto reader = [](const std::string& path, const asc_fish::RecordingTopics& t) {
    return asc_fish::readBagRecording(path, asc_fish::BagTopics{t.command, t.pose, t.joints});
  };
  return asc_fish::fitModelMain(argc, argv, reader, std::cout, std::cerr);
}

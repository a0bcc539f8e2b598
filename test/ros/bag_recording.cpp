// Bags for system identification: a simulated recording survives the round trip through a bag,
// sensor_msgs/JointState works as the command topic, and a missing topic, a wrong message type or
// a missing file is named.
#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <ros/time.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/JointState.h>

#include <cmath>

#include <cstdio>
#include <filesystem>

#include "asc_fish/core/sim/fish_sim.h"
#include "asc_fish/core/sim/sim_recording.h"
#include "asc_fish/core/sysid/synthetic_fish.h"
#include "asc_fish/ros/bag_recording.h"

namespace asc_fish {
namespace {

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("asc_fish_bag_recording_" + name)).string();
}

Recording simulated(double seconds) {
  FishSim sim(defaultModelPath());
  return simulateRecording(&sim, handGait(), seconds, "sim");
}

TEST(BagRecording, RoundTrip) {
  const Recording rec = simulated(2.0);
  const std::string path = tempPath("round_trip.bag");
  writeBagRecording(rec, path, BagTopics{});
  const Recording back = readBagRecording(path, BagTopics{});
  ASSERT_EQ(back.commands.size(), rec.commands.size());
  ASSERT_EQ(back.poses.size(), rec.poses.size());
  ASSERT_EQ(back.joints.size(), rec.joints.size());
  for (std::size_t i = 0; i < rec.poses.size(); ++i) {
    EXPECT_NEAR(back.poses[i].t, rec.poses[i].t + 1.0, 1e-6);
    EXPECT_NEAR(back.poses[i].pose.x, rec.poses[i].pose.x, 1e-12);
    EXPECT_NEAR(back.poses[i].pose.yaw, rec.poses[i].pose.yaw, 1e-9);
  }
  for (std::size_t i = 0; i < rec.commands.size(); ++i) {
    EXPECT_TRUE(back.commands[i].q.isApprox(rec.commands[i].q)) << i;
  }
  EXPECT_EQ(back.name, path);
  std::remove(path.c_str());
}

TEST(BagRecording, JointStateCommandsAndMissingTopics) {
  const Recording rec = simulated(1.0);
  const std::string path = tempPath("joint_state.bag");
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    for (const TimedCommand& c : rec.commands) {
      sensor_msgs::JointState js;
      js.header.stamp = ros::Time(c.t + 5.0);
      js.name = {"joint4", "joint3", "joint2", "joint1"};  // any order is accepted
      js.position = {c.q[3], c.q[2], c.q[1], c.q[0]};
      bag.write("/real/servo_targets", js.header.stamp, js);
    }
    for (const TimedPose& p : rec.poses) {
      nav_msgs::Odometry od;
      od.header.stamp = ros::Time(p.t + 5.0);
      od.pose.pose.position.x = p.pose.x;
      od.pose.pose.orientation.z = std::sin(0.5 * p.pose.yaw);
      od.pose.pose.orientation.w = std::cos(0.5 * p.pose.yaw);
      bag.write("/fish/odom", od.header.stamp, od);
    }
  }
  BagTopics topics;
  topics.command = "/real/servo_targets";
  const Recording back = readBagRecording(path, topics);
  ASSERT_EQ(back.commands.size(), rec.commands.size());
  for (std::size_t i = 0; i < rec.commands.size(); ++i) {
    EXPECT_TRUE(back.commands[i].q.isApprox(rec.commands[i].q)) << i;
    EXPECT_NEAR(back.commands[i].t, rec.commands[i].t + 5.0, 1e-6);
  }
  EXPECT_TRUE(back.joints.empty());  // optional topic, absent
  EXPECT_NEAR(back.poses[10].pose.yaw, rec.poses[10].pose.yaw, 1e-9);

  topics.pose = "/tracker/pose";
  try {
    readBagRecording(path, topics);
    FAIL() << "no exception";
  } catch (const RecordingError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("has no topic /tracker/pose"), std::string::npos) << what;
    EXPECT_NE(what.find("/real/servo_targets (sensor_msgs/JointState)"), std::string::npos) << what;
  }
  std::remove(path.c_str());
  EXPECT_THROW(readBagRecording(tempPath("does_not_exist.bag"), BagTopics{}), RecordingError);
}

// record.launch in the root namespace records relative names ("fish/odom"): the default flags
// ("/fish/odom") find them, and a relative flag finds an absolute name.
TEST(BagRecording, RelativeAndAbsoluteTopicNamesAreOneTopic) {
  const Recording rec = simulated(1.0);
  const std::string path = tempPath("relative_names.bag");
  writeBagRecording(rec, path, BagTopics{"fish/servo_command", "fish/odom", "fish/joint_states"});
  const Recording back = readBagRecording(path, BagTopics{});
  EXPECT_EQ(back.commands.size(), rec.commands.size());
  EXPECT_EQ(back.poses.size(), rec.poses.size());
  EXPECT_EQ(back.joints.size(), rec.joints.size());
  EXPECT_EQ(back.pose_topic, "fish/odom");
  std::remove(path.c_str());

  writeBagRecording(rec, path, BagTopics{});
  const Recording again = readBagRecording(path, BagTopics{"fish/servo_command", "fish/odom", "fish/joint_states"});
  EXPECT_EQ(again.poses.size(), rec.poses.size());
  EXPECT_EQ(again.joints.size(), rec.joints.size());
  std::remove(path.c_str());
}

// A graph launched in a namespace (run.launch under <group ns="fish1">) records /fish1/fish/odom:
// the default names find it; with two namespaces in one bag the default is ambiguous and refused.
TEST(BagRecording, ANamespacedRecordingIsFoundByItsDefaultNamesUnlessAmbiguous) {
  const Recording rec = simulated(1.0);
  const std::string path = tempPath("namespaced.bag");
  writeBagRecording(rec, path, BagTopics{"/fish1/fish/servo_command", "/fish1/fish/odom", "/fish1/fish/joint_states"});
  const Recording back = readBagRecording(path, BagTopics{});
  EXPECT_EQ(back.poses.size(), rec.poses.size());
  EXPECT_EQ(back.joints.size(), rec.joints.size());
  EXPECT_EQ(back.pose_topic, "/fish1/fish/odom");
  EXPECT_EQ(back.command_topic, "/fish1/fish/servo_command");
  {
    rosbag::Bag bag(path, rosbag::bagmode::Append);
    nav_msgs::Odometry o;
    o.header.stamp = ros::Time(1.0);
    o.pose.pose.orientation.w = 1.0;
    bag.write("/fish2/fish/odom", o.header.stamp, o);
  }
  try {
    readBagRecording(path, BagTopics{});
    ADD_FAILURE() << "two namespaced fish/odom topics were not refused";
  } catch (const RecordingError& e) {
    EXPECT_NE(std::string(e.what()).find("has no topic /fish/odom"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("/fish2/fish/odom"), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}

TEST(BagRecording, WrongMessageTypeIsNamed) {
  const Recording rec = simulated(1.0);
  const std::string path = tempPath("wrong_type.bag");
  BagTopics swapped{"/fish/odom", "/fish/servo_command", ""};  // commands written where poses are read
  writeBagRecording(rec, path, swapped);
  try {
    readBagRecording(path, BagTopics{});
    FAIL() << "no exception";
  } catch (const RecordingError& e) {
    EXPECT_NE(std::string(e.what()).find("/fish/servo_command is nav_msgs/Odometry"), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}

}  // namespace
}  // namespace asc_fish

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::Time::init();
  return RUN_ALL_TESTS();
}

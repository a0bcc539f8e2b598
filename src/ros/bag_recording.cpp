#include "asc_fish/ros/bag_recording.h"

#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/JointState.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "asc_fish/JointCommand.h"
#include "asc_fish/core/servo/joint_command_parser.h"
#include "asc_fish/ros/fish_state_msgs.h"

namespace asc_fish {
namespace {

double stampOf(const std_msgs::Header& header, const rosbag::MessageInstance& m) {
  return header.stamp.isZero() ? m.getTime().toSec() : header.stamp.toSec();
}

std::string at(const std::string& path, const std::string& topic, double t) {
  std::ostringstream s;
  s.precision(6);
  s << std::fixed << "bag '" << path << "', topic " << topic << ", t = " << t << " s";
  return s.str();
}

JointVector jointsOf(const std::vector<std::string>& names, const std::vector<double>& positions, double t,
                     const std::string& path, const std::string& topic) {
  JointVector q;
  if (const auto reason = parseJointCommand(names, positions, t, &q)) {
    throw RecordingError(at(path, topic, t) + ": malformed joint message (" + rejectReasonName(*reason) + ")");
  }
  return q;
}

}  // namespace

Recording readBagRecording(const std::string& path, const BagTopics& topics_given) {
  if (!std::filesystem::is_regular_file(path)) throw RecordingError("bag not found: '" + path + "'");
  rosbag::Bag bag;
  try {
    bag.open(path, rosbag::bagmode::Read);
  } catch (const rosbag::BagUnindexedException&) {
    // What rosbag record leaves when it is killed (NAME.bag.active): the index is written on closing.
    throw RecordingError("bag '" + path + "' was not closed by its recorder (unindexed); write a closed copy with "
                         "`rosrun asc_fish analyze --repair " + path + " OUT.bag` and give OUT.bag");
  } catch (const rosbag::BagException& e) {
    throw RecordingError("cannot open bag '" + path + "': " + e.what());
  }
  std::map<std::string, std::string> types;  // topic -> datatype
  {
    rosbag::View all(bag);
    for (const rosbag::ConnectionInfo* c : all.getConnections()) types[c->topic] = c->datatype;
  }
  // record.launch in the root namespace records "fish/odom", a recorder given "/fish/odom" records
  // that: both name one topic, so a flag in either spelling finds it. A graph launched in a
  // namespace records "/NS/fish/odom": the one topic ending in the name is it (two or more are
  // ambiguous, and the missing topic is named with the bag's topics).
  auto spelled = [&](const std::string& topic) {
    if (topic.empty() || types.count(topic)) return topic;
    const std::string bare = topic.front() == '/' ? topic.substr(1) : topic;
    const std::string other = topic.front() == '/' ? bare : "/" + topic;
    if (types.count(other)) return other;
    std::string found;
    int matches = 0;
    for (const auto& entry : types) {
      const std::string& t = entry.first;
      if (t.size() > bare.size() && t.compare(t.size() - bare.size(), bare.size(), bare) == 0 &&
          t[t.size() - bare.size() - 1] == '/') {
        found = t;
        ++matches;
      }
    }
    return matches == 1 ? found : topic;
  };
  BagTopics topics{topics_given};
  topics.command = spelled(topics.command);
  topics.pose = spelled(topics.pose);
  topics.joints = spelled(topics.joints);
  auto require = [&](const std::string& topic, const std::vector<std::string>& accepted) {
    const auto it = types.find(topic);
    if (it == types.end()) {
      std::string have;
      for (const auto& [t, type] : types) have += (have.empty() ? "" : ", ") + t + " (" + type + ")";
      throw RecordingError("bag '" + path + "' has no topic " + topic + " (it has: " + (have.empty() ? "nothing" : have) +
                           "); name the right one with the topic flags");
    }
    for (const auto& a : accepted) {
      if (it->second == a) return;
    }
    std::string want;
    for (const auto& a : accepted) want += (want.empty() ? "" : " or ") + a;
    throw RecordingError("bag '" + path + "', topic " + topic + " is " + it->second + ", expected " + want);
  };
  require(topics.command, {"asc_fish/JointCommand", "sensor_msgs/JointState"});
  require(topics.pose, {"nav_msgs/Odometry"});
  const bool with_joints = !topics.joints.empty() && types.count(topics.joints) > 0;
  if (with_joints) require(topics.joints, {"sensor_msgs/JointState"});

  Recording rec;
  rec.name = path;
  rec.command_topic = topics.command;
  rec.pose_topic = topics.pose;
  rec.joint_topic = topics.joints;
  std::vector<std::string> wanted{topics.command, topics.pose};
  if (with_joints) wanted.push_back(topics.joints);
  rosbag::View view(bag, rosbag::TopicQuery(wanted));
  for (const rosbag::MessageInstance& m : view) {
    const std::string& topic = m.getTopic();
    if (topic == topics.command) {
      if (auto jc = m.instantiate<JointCommand>()) {
        const double t = stampOf(jc->header, m);
        rec.commands.push_back({t, jointsOf(jc->name, jc->position, t, path, topic)});
      } else if (auto js = m.instantiate<sensor_msgs::JointState>()) {
        const double t = stampOf(js->header, m);
        rec.commands.push_back({t, jointsOf(js->name, js->position, t, path, topic)});
      }
    } else if (topic == topics.pose) {
      if (auto od = m.instantiate<nav_msgs::Odometry>()) {
        const double t = stampOf(od->header, m);
        rec.poses.push_back({t, Pose2D{od->pose.pose.position.x, od->pose.pose.position.y, yawOf(od->pose.pose.orientation)}});
      }
    } else if (with_joints && topic == topics.joints) {
      if (auto js = m.instantiate<sensor_msgs::JointState>()) {
        const double t = stampOf(js->header, m);
        rec.joints.push_back({t, jointsOf(js->name, js->position, t, path, topic)});
      }
    }
  }
  // Kept in bag order: stamps going backwards (a clock jump) are refused by cleanRecording, with
  // the topic and the time.
  return rec;
}

void writeBagRecording(const Recording& rec, const std::string& path, const BagTopics& topics, double time_offset) {
  rosbag::Bag bag;
  try {
    bag.open(path, rosbag::bagmode::Write);
  } catch (const rosbag::BagException& e) {
    throw RecordingError("cannot write bag '" + path + "': " + e.what());
  }
  const auto& names = jointNames();
  auto stamp = [&](double t) { return ros::Time(t + time_offset); };
  for (const TimedCommand& c : rec.commands) {
    JointCommand msg;
    msg.header.stamp = stamp(c.t);
    msg.name.assign(names.begin(), names.end());
    msg.position.assign(c.q.data(), c.q.data() + kNumJoints);
    bag.write(topics.command, msg.header.stamp, msg);
  }
  for (const TimedPose& p : rec.poses) {
    nav_msgs::Odometry msg;
    msg.header.stamp = stamp(p.t);
    msg.header.frame_id = "world";
    msg.child_frame_id = "fish/head";
    msg.pose.pose.position.x = p.pose.x;
    msg.pose.pose.position.y = p.pose.y;
    msg.pose.pose.orientation.z = std::sin(0.5 * p.pose.yaw);
    msg.pose.pose.orientation.w = std::cos(0.5 * p.pose.yaw);
    bag.write(topics.pose, msg.header.stamp, msg);
  }
  if (!topics.joints.empty()) {
    for (const TimedJoints& j : rec.joints) {
      sensor_msgs::JointState msg;
      msg.header.stamp = stamp(j.t);
      msg.name.assign(names.begin(), names.end());
      msg.position.assign(j.q.data(), j.q.data() + kNumJoints);
      bag.write(topics.joints, msg.header.stamp, msg);
    }
  }
  bag.close();
}

}  // namespace asc_fish

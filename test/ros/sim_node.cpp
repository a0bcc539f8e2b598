// mujoco_fish_sim in paced mode: what it publishes, its tf tree, reset, and bad commands.
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/UInt64.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <asc_fish/JointCommand.h>
#include <asc_fish/ResetSim.h>

#include <cmath>
#include <limits>
#include <mutex>

#include "rostest_support.h"

namespace {

struct Recorder {
  std::mutex m;
  std::vector<sensor_msgs::JointState> joints;
  std::vector<nav_msgs::Odometry> odoms;
  uint64_t rejected = 0;
  bool have_rejected = false;
  void onJoints(const sensor_msgs::JointState& msg) {
    std::lock_guard<std::mutex> l(m);
    joints.push_back(msg);
  }
  void onOdom(const nav_msgs::Odometry& msg) {
    std::lock_guard<std::mutex> l(m);
    odoms.push_back(msg);
  }
  void onRejected(const std_msgs::UInt64& msg) {
    std::lock_guard<std::mutex> l(m);
    rejected = msg.data;
    have_rejected = true;
  }
  nav_msgs::Odometry lastOdom() {
    std::lock_guard<std::mutex> l(m);
    return odoms.back();
  }
};

using asc_fish::test::waitFor;

asc_fish::JointCommand command(const std::vector<double>& q) {
  asc_fish::JointCommand c;
  c.header.stamp = ros::Time::now();
  c.name = {"joint1", "joint2", "joint3", "joint4"};
  c.position = q;
  return c;
}

class SimNodeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    joints_sub_ = nh_.subscribe("fish/joint_states", 100, &Recorder::onJoints, &rec_);
    odom_sub_ = nh_.subscribe("fish/odom", 100, &Recorder::onOdom, &rec_);
    rejected_sub_ = nh_.subscribe("mujoco_fish_sim/rejected_commands", 10, &Recorder::onRejected, &rec_);
    cmd_pub_ = nh_.advertise<asc_fish::JointCommand>("fish/servo_command", 10);
    ASSERT_TRUE(ros::service::waitForService("mujoco_fish_sim/reset", ros::Duration(20.0)));
    ASSERT_TRUE(waitFor([&] { return cmd_pub_.getNumSubscribers() > 0 && rec_.odoms.size() > 5; }, 20.0));
  }
  ros::NodeHandle nh_;
  Recorder rec_;
  ros::Subscriber joints_sub_, odom_sub_, rejected_sub_;
  ros::Publisher cmd_pub_;
};

TEST_F(SimNodeTest, PublishesJointStatesAndOdometryAtTheControlRate) {
  rec_.joints.clear();
  rec_.odoms.clear();
  ASSERT_TRUE(waitFor([&] { return rec_.joints.size() > 60; }, 10.0));
  std::lock_guard<std::mutex> l(rec_.m);
  const auto& js = rec_.joints;
  for (const auto& j : js) {
    ASSERT_EQ(j.name, (std::vector<std::string>{"joint1", "joint2", "joint3", "joint4"}));
    ASSERT_EQ(j.position.size(), 4u);
    ASSERT_EQ(j.velocity.size(), 4u);
    ASSERT_EQ(j.effort.size(), 4u);
  }
  // One message per control period of sim time (50 Hz).
  const double span = (js.back().header.stamp - js.front().header.stamp).toSec();
  EXPECT_NEAR((js.size() - 1) / span, 50.0, 0.5);
  for (size_t i = 1; i < js.size(); ++i) {
    EXPECT_NEAR((js[i].header.stamp - js[i - 1].header.stamp).toSec(), 0.02, 1e-6);
  }
  ASSERT_FALSE(rec_.odoms.empty());
  EXPECT_EQ(rec_.odoms.back().header.frame_id, "world");
  EXPECT_EQ(rec_.odoms.back().child_frame_id, "fish/head");
  // The sim is the clock: its stamps are ROS time.
  EXPECT_NEAR((ros::Time::now() - js.back().header.stamp).toSec(), 0.0, 0.1);
}

TEST_F(SimNodeTest, TfTreeIsComplete) {
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);
  const ros::Time t = rec_.lastOdom().header.stamp;
  ros::Duration(0.5).sleep();
  for (const char* frame : {"fish/head", "fish/link1", "fish/link2", "fish/link3", "fish/link4"}) {
    std::string err;
    EXPECT_TRUE(buffer.canTransform("world", frame, ros::Time(0), ros::Duration(5.0), &err)) << frame << ": " << err;
  }
  // At rest, straight: link4's frame is 0.477 m behind the nose.
  const auto tail = buffer.lookupTransform("fish/head", "fish/link4", ros::Time(0));
  EXPECT_NEAR(tail.transform.translation.x, -0.477, 0.05);
  (void)t;
}

TEST_F(SimNodeTest, ResetPutsTheFishAtTheRequestedPose) {
  asc_fish::ResetSim srv;
  srv.request.x = 1.5;
  srv.request.y = -0.5;
  srv.request.yaw = 0.7;
  ASSERT_TRUE(ros::service::call("mujoco_fish_sim/reset", srv));
  EXPECT_TRUE(srv.response.success) << srv.response.message;
  const size_t n = rec_.odoms.size();
  ASSERT_TRUE(waitFor([&] { return rec_.odoms.size() > n + 2; }, 5.0));
  const auto odom = rec_.lastOdom();
  EXPECT_NEAR(odom.pose.pose.position.x, 1.5, 0.01);
  EXPECT_NEAR(odom.pose.pose.position.y, -0.5, 0.01);
  EXPECT_NEAR(2.0 * std::atan2(odom.pose.pose.orientation.z, odom.pose.pose.orientation.w), 0.7, 0.01);
  // A non-finite pose is refused.
  srv.request.x = std::numeric_limits<double>::quiet_NaN();
  ASSERT_TRUE(ros::service::call("mujoco_fish_sim/reset", srv));
  EXPECT_FALSE(srv.response.success);
}

TEST_F(SimNodeTest, ServoCommandsMoveTheJoints) {
  cmd_pub_.publish(command({0.3, -0.3, 0.3, -0.3}));
  ASSERT_TRUE(waitFor([&] {
    std::lock_guard<std::mutex> l(rec_.m);
    return !rec_.joints.empty() && rec_.joints.back().position[0] > 0.2 && rec_.joints.back().position[1] < -0.2;
  }, 10.0));
}

TEST_F(SimNodeTest, BadCommandsAreRejectedCountedAndTheLastGoodOneHolds) {
  // From rest, straight: the good command (all joints at 0) puts no load on the servos, so the joints
  // stay at 0 unless a bad command got through.
  asc_fish::ResetSim srv;
  ASSERT_TRUE(ros::service::call("mujoco_fish_sim/reset", srv));
  cmd_pub_.publish(command({0.0, 0.0, 0.0, 0.0}));
  ASSERT_TRUE(waitFor([&] { return rec_.have_rejected; }, 5.0));
  const uint64_t before = rec_.rejected;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  cmd_pub_.publish(command({0.5, nan, 0.5, 0.5}));
  cmd_pub_.publish(command({0.5, 0.5, 0.5}));
  auto unknown = command({0.5, 0.5, 0.5, 0.5});
  unknown.name[2] = "fin";
  cmd_pub_.publish(unknown);
  cmd_pub_.publish(command({0.5, std::numeric_limits<double>::infinity(), 0.5, 0.5}));
  ASSERT_TRUE(waitFor([&] { return rec_.rejected >= before + 4; }, 5.0));
  EXPECT_EQ(rec_.rejected, before + 4);
  ros::Duration(0.5).sleep();
  std::lock_guard<std::mutex> l(rec_.m);
  for (double q : rec_.joints.back().position) EXPECT_NEAR(q, 0.0, 1e-3) << "the last good command holds";
}

}  // namespace

int main(int argc, char** argv) { return asc_fish::test::rostestMain(argc, argv, "sim_node_test", 2); }

// Lockstep: this test is the controller. It answers each joint state with the hand gait's command
// stamped with that state's time. Two runs of the same sequence give identical poses, equal to the
// same episode run on the FishSim core in process.
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>

#include <asc_fish/JointCommand.h>
#include <asc_fish/ResetSim.h>

#include <cmath>
#include <condition_variable>
#include <map>
#include <mutex>

#include "asc_fish/core/sim/fish_sim.h"
#include "asc_fish/core/cpg/travelling_wave.h"

#include "rostest_support.h"

namespace {

constexpr int kTicks = 150;
constexpr double kPeriod = 0.02;

class Controller {
 public:
  explicit Controller(ros::NodeHandle& nh) {
    pub_ = nh.advertise<asc_fish::JointCommand>("fish/servo_command", 10);
    odom_sub_ = nh.subscribe("fish/odom", 200, &Controller::onOdom, this, ros::TransportHints().tcpNoDelay());
    joint_sub_ = nh.subscribe("fish/joint_states", 200, &Controller::onJoints, this,
                              ros::TransportHints().tcpNoDelay());
  }
  bool connected() const { return pub_.getNumSubscribers() > 0 && odom_sub_.getNumPublishers() > 0; }

  // Resets the sim, answers kTicks ticks, and returns the odometry of the state after the last command.
  bool runEpisode(nav_msgs::Odometry* final_odom) {
    asc_fish::ResetSim srv;
    {
      std::lock_guard<std::mutex> l(m_);
      armed_ = false;
    }
    if (!ros::service::call("mujoco_fish_sim/reset", srv) || !srv.response.success) return false;
    std::unique_lock<std::mutex> l(m_);
    start_ = srv.response.stamp;
    armed_ = true;
    done_ = false;
    answer(start_);  // the reset state may have gone by before the service returned
    const ros::Time last = start_ + ros::Duration(kTicks * kPeriod);
    const bool ok = cv_.wait_for(l, std::chrono::seconds(60), [&] { return done_ && odoms_.count(last.toNSec()); });
    armed_ = false;
    if (ok) *final_odom = odoms_[last.toNSec()];
    return ok;
  }

 private:
  void answer(const ros::Time& stamp) {
    const long k = std::lround((stamp - start_).toSec() / kPeriod);
    if (k >= kTicks) {
      done_ = true;
      cv_.notify_all();
      return;
    }
    const asc_fish::JointVector q = asc_fish::handGait().at(k * kPeriod);
    asc_fish::JointCommand c;
    c.header.stamp = stamp;
    c.name = {"joint1", "joint2", "joint3", "joint4"};
    c.position.assign(q.data(), q.data() + 4);
    pub_.publish(c);
  }
  void onOdom(const nav_msgs::Odometry& msg) {
    std::lock_guard<std::mutex> l(m_);
    odoms_[msg.header.stamp.toNSec()] = msg;
    cv_.notify_all();
  }
  void onJoints(const sensor_msgs::JointState& msg) {
    std::lock_guard<std::mutex> l(m_);
    if (armed_ && msg.header.stamp >= start_) answer(msg.header.stamp);
  }
  std::mutex m_;
  ros::Publisher pub_;
  ros::Subscriber odom_sub_, joint_sub_;
  std::condition_variable cv_;
  std::map<uint64_t, nav_msgs::Odometry> odoms_;
  ros::Time start_;
  bool armed_ = false, done_ = false;
};

TEST(SimLockstep, SameCommandsGiveIdenticalPosesAndMatchTheCore) {
  ros::NodeHandle nh;
  Controller controller(nh);
  ASSERT_TRUE(ros::service::waitForService("mujoco_fish_sim/reset", ros::Duration(20.0)));
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(20.0);
  while (!controller.connected() && ros::WallTime::now() < end) ros::WallDuration(0.05).sleep();
  ASSERT_TRUE(controller.connected());

  nav_msgs::Odometry a, b;
  ASSERT_TRUE(controller.runEpisode(&a));
  ASSERT_TRUE(controller.runEpisode(&b));
  // The same episode in process, on the core.
  asc_fish::FishSim sim(asc_fish::defaultModelPath());
  for (int k = 0; k < kTicks; ++k) ASSERT_TRUE(sim.step(asc_fish::handGait().at(k * kPeriod)).ok);
  const asc_fish::FishState core = sim.observe();

  EXPECT_EQ(a.pose.pose.position.x, b.pose.pose.position.x);
  EXPECT_EQ(a.pose.pose.position.y, b.pose.pose.position.y);
  EXPECT_EQ(a.pose.pose.orientation.z, b.pose.pose.orientation.z);
  EXPECT_GT(a.pose.pose.position.x, 0.05) << "the fish swam";
  EXPECT_NEAR(a.pose.pose.position.x, core.pose.x, 1e-12);
  EXPECT_NEAR(a.pose.pose.position.y, core.pose.y, 1e-12);
}

}  // namespace

int main(int argc, char** argv) { return asc_fish::test::rostestMain(argc, argv, "sim_lockstep_test", 2); }

// servo_driver against the emulated Maestro: the bytes it writes, the positions it reports, the
// clamp, the watchdog, and surviving the port vanishing and coming back.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>

#include "asc_fish/JointCommand.h"
#include "asc_fish/core/sim/fish_types.h"
#include "node_runner.h"
#include "rostest_support.h"

namespace asc_fish {
namespace {

using test::spinUntil;

class ServoDriverNodeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(ros::param::get("/emulator_dir", dir_));
    cmd_ = nh_.advertise<JointCommand>("fish/servo_command", 10);
    states_ = nh_.subscribe("fish/joint_states", 100, &ServoDriverNodeTest::onState, this);
    ASSERT_TRUE(spinUntil([&] { return cmd_.getNumSubscribers() > 0 && states_.getNumPublishers() > 0; }, 30.0));
  }
  void onState(const sensor_msgs::JointState::ConstPtr& m) {
    last_ = *m;
    ++count_;
  }
  // Publishes a command at 50 Hz until `done` or the time runs out.
  bool command(const std::vector<double>& q, const std::function<bool()>& done, double seconds) {
    JointCommand m;
    m.name = {"joint1", "joint2", "joint3", "joint4"};
    m.position = q;
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(seconds);
    while (ros::ok() && ros::WallTime::now() < end) {
      m.header.stamp = ros::Time::now();
      cmd_.publish(m);
      if (spinUntil(done, 0.02)) return true;
    }
    return false;
  }
  bool at(const std::vector<double>& q, double tol = 1e-3) const {
    if (last_.position.size() != 4) return false;
    for (int j = 0; j < 4; ++j) {
      if (!(std::abs(last_.position[j] - q[j]) < tol)) return false;
    }
    return true;
  }
  std::string log() const {
    std::ifstream f(dir_ + "/log");
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
  }

  ros::NodeHandle nh_;
  ros::Publisher cmd_;
  ros::Subscriber states_;
  sensor_msgs::JointState last_;
  int count_ = 0;
  std::string dir_;
};

TEST_F(ServoDriverNodeTest, WritesTheRightBytesAndReportsPositions) {
  // Within a quarter microsecond (2.5e-4 rad here): the ramp has ended on the exact target.
  ASSERT_TRUE(command({0.1, 0.1, -0.2, 0.0}, [&] { return at({0.1, 0.1, -0.2, 0.0}, 2e-4); }, 10.0))
      << "last reported " << (last_.position.empty() ? -99 : last_.position[0]);
  EXPECT_EQ(last_.name, (std::vector<std::string>{"joint1", "joint2", "joint3", "joint4"}));
  EXPECT_TRUE(last_.effort.empty());
  const std::string bytes = log();
  // 0.1 rad on channel 0: 1600 us = 6400 qus = 0x1900 -> 7-bit pair 0x00 0x32.
  EXPECT_NE(bytes.find("84 00 00 32\n"), std::string::npos);
  // joint2 is reversed: 1400 us = 5600 qus -> 0x60 0x2b.
  EXPECT_NE(bytes.find("84 01 60 2b\n"), std::string::npos);
  // joint3 -0.2 rad: 1300 us = 5200 qus -> 0x50 0x28.
  EXPECT_NE(bytes.find("84 02 50 28\n"), std::string::npos);
  // joint4 on channel 5 at its centre, 6000 qus -> 0x70 0x2e; and its position is queried there.
  EXPECT_NE(bytes.find("84 05 70 2e\n"), std::string::npos);
  EXPECT_NE(bytes.find("90 05\n"), std::string::npos);
  EXPECT_NE(bytes.find("a1\n"), std::string::npos);               // Get Errors
  // Set Speed at connect: 2 rad/s * 1000 us/rad = 80 quarter-us per 10 ms = 0x50.
  EXPECT_NE(bytes.find("87 00 50 00\n"), std::string::npos);
  // The rate limit (2 rad/s) makes joint1 ramp from 6000 to 6400 qus: several targets in between,
  // none more than 2 rad/s * max_dt (0.1 s) = 800 qus from the previous one.
  std::istringstream lines(bytes);
  std::string line;
  int intermediate = 0, previous = -1, largest_step = 0;
  while (std::getline(lines, line)) {
    unsigned op, ch, lo, hi;
    if (std::sscanf(line.c_str(), "%x %x %x %x", &op, &ch, &lo, &hi) != 4 || op != 0x84 || ch != 0) continue;
    const int v = static_cast<int>(lo | (hi << 7));
    if (v > 6000 && v < 6400) ++intermediate;
    if (previous >= 0) largest_step = std::max(largest_step, std::abs(v - previous));
    previous = v;
  }
  EXPECT_GE(intermediate, 2);
  EXPECT_LE(largest_step, 800);
}

TEST_F(ServoDriverNodeTest, ClampsToTheJointLimitAndIgnoresNan) {
  ASSERT_TRUE(command({2.0, 0.0, 0.0, 0.0}, [&] { return at({kJointLimit, 0.0, 0.0, 0.0}); }, 10.0));
  const int before = count_;
  const double q0 = last_.position[0];
  command({std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0, 0.0}, [] { return false; }, 0.2);
  EXPECT_GT(count_, before);
  EXPECT_NEAR(last_.position[0], q0, 1e-3);  // still fresh from the last good command: no jump
  for (double q : last_.position) EXPECT_TRUE(std::isfinite(q));
}

TEST_F(ServoDriverNodeTest, WatchdogGoesToTheSafePoseWhenCommandsStop) {
  ASSERT_TRUE(command({0.3, 0.3, 0.3, 0.3}, [&] { return at({0.3, 0.3, 0.3, 0.3}); }, 10.0));
  EXPECT_TRUE(spinUntil([&] { return at({0.0, 0.05, 0.0, 0.0}); }, 5.0));
}

TEST_F(ServoDriverNodeTest, SurvivesThePortVanishingAndComesBack) {
  ASSERT_TRUE(command({0.2, 0.0, 0.0, 0.0}, [&] { return at({0.2, 0.0, 0.0, 0.0}); }, 10.0));
  { std::ofstream(dir_ + "/drop") << "x"; }
  // Wait until the states stop: the driver lost the port.
  int seen = count_;
  ros::WallTime quiet_since = ros::WallTime::now();
  ASSERT_TRUE(command({0.2, 0.0, 0.0, 0.0}, [&] {
    if (count_ != seen) {
      seen = count_;
      quiet_since = ros::WallTime::now();
    }
    return (ros::WallTime::now() - quiet_since).toSec() > 0.5;
  }, 5.0));
  ros::WallDuration(1.0).sleep();  // some reopen attempts fail while it is gone
  std::remove((dir_ + "/drop").c_str());
  const int after_drop = count_;
  ASSERT_TRUE(command({-0.2, 0.0, 0.0, 0.0},
                      [&] { return count_ > after_drop + 5 && at({-0.2, 0.0, 0.0, 0.0}); }, 10.0))
      << "the driver did not come back";
  const std::string bytes = log();
  EXPECT_NE(bytes.find("# dropped"), std::string::npos);
  EXPECT_NE(bytes.find("# restored"), std::string::npos);
}

}  // namespace
}  // namespace asc_fish

int main(int argc, char** argv) { return asc_fish::test::rostestMain(argc, argv, "servo_driver_node_test"); }

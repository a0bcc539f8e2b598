#include <gtest/gtest.h>
#include <ros/ros.h>

#include "node_runner.h"
#include "rostest_support.h"

namespace asc_fish {
namespace {

const test::Refusals expectRefused{"servo_driver", "Maestro on"};

TEST(ServoDriverBadParams, EmptyPort) { expectRefused("drv_b1", "port", std::string(""), "port = : must not be empty"); }
TEST(ServoDriverBadParams, ChannelOutOfRange) {
  expectRefused("drv_b2", "channels", std::vector<int>{0, 1, 2, 30}, "channels = {0,1,2,30}");
}
TEST(ServoDriverBadParams, SharedChannel) {
  expectRefused("drv_b3", "channels", std::vector<int>{0, 1, 1, 3}, "channel of joint3 is 1, already used by joint2");
}
TEST(ServoDriverBadParams, ZeroDirection) {
  expectRefused("drv_b4", "direction", std::vector<int>{1, 0, 1, 1}, "direction of joint2 must be 1 or -1, got 0");
}
TEST(ServoDriverBadParams, UnknownTimeoutAction) {
  expectRefused("drv_b5", "timeout_action", std::string("panic"), "timeout_action = panic");
}
TEST(ServoDriverBadParams, CentreOutsideThePulseRange) {
  expectRefused("drv_b6", "centre_us", std::vector<double>{1500, 1500, 2600, 1500},
                "centre_us of joint3 must lie strictly inside [500, 2500], got 2600");
}
TEST(ServoDriverBadParams, NegativeCommandTimeout) {
  expectRefused("drv_b7", "command_timeout", -0.2, "command_timeout = -0.2");
}
TEST(ServoDriverBadParams, ReconnectMaxBelowMin) {
  ros::param::set("/drv_b8/reconnect_min", 2.0);
  expectRefused("drv_b8", "reconnect_max", 1.0, "reconnect_max = 1");
}

TEST(ServoDriverBadParams, ADoubleWhereAnIntegerIsExpected) {
  // roscpp would read 1200.7 as 1201 baud, and a list entry 3.9 as channel 3.
  expectRefused("drv_b9", "baud", 1200.7, "baud = 1200.7 is a double where an integer is expected");
  expectRefused("drv_b10", "board_acceleration", 2.0, "board_acceleration = 2.0 is a double");
  XmlRpc::XmlRpcValue channels;  // [0, 1, 2, 3.9]: ints, then a double
  for (int i = 0; i < 3; ++i) channels[i] = i;
  channels[3] = 3.9;
  expectRefused("drv_b11", "channels", channels, "channels entry 3 = 3.9 is a double where an integer is expected");
}

TEST(ServoDriverBadParams, GoodParametersStartEvenWithoutTheBoard) {
  // No board on this port: the driver must start and keep retrying, not exit.
  ros::param::set("/drv_good/port", std::string("/nonexistent/ttyACM9"));
  const test::NodeRun run = test::expectStarts("servo_driver", "drv_good", "Maestro on /nonexistent/ttyACM9");
  EXPECT_NE(run.output.find("cannot open /nonexistent/ttyACM9"), std::string::npos) << run.output;
}

}  // namespace
}  // namespace asc_fish

int main(int argc, char** argv) { return asc_fish::test::rostestMain(argc, argv, "servo_driver_bad_params_test"); }

#include <gtest/gtest.h>
#include <ros/ros.h>

#include "node_runner.h"
#include "rostest_support.h"

namespace asc_fish {
namespace {

const test::Refusals expectRefused{"servo_mux", "trigger cpg"};

TEST(ServoMuxBadParams, UnknownTrigger) { expectRefused("mux_b1", "trigger", std::string("sideways"), "sideways"); }
TEST(ServoMuxBadParams, NegativeRate) { expectRefused("mux_b2", "rate", -5.0, "-5"); }
TEST(ServoMuxBadParams, KlAboveTheJointLimit) { expectRefused("mux_b3", "compensation_limit", 2.5, "2.5"); }
TEST(ServoMuxBadParams, ZeroTimeout) { expectRefused("mux_b4", "cpg_timeout", 0.0, "0"); }
TEST(ServoMuxBadParams, SafePoseOfWrongLength) {
  expectRefused("mux_b5", "safe_pose", std::vector<double>{0.0, 0.1}, "0.1");
}
TEST(ServoMuxBadParams, LimitBeyondFiftyDegrees) {
  expectRefused("mux_b6", "upper_limits", std::vector<double>{0.5, 0.5, 1.2, 0.5}, "1.2");
}
TEST(ServoMuxBadParams, WrongType) { expectRefused("mux_b7", "wait_for_compensation", std::string("maybe"), "maybe"); }

TEST(ServoMuxBadParams, SafePoseOutsideNarrowerLimits) {
  ros::param::set("/mux_b8/upper_limits", std::vector<double>{0.5, 0.5, 0.5, 0.5});
  expectRefused("mux_b8", "safe_pose", std::vector<double>{0.0, 0.0, 0.0, 0.7}, "0.7");
}

TEST(ServoMuxBadParams, TwoBadParametersAreBothNamed) {
  ros::param::set("/mux_b9/rate", -5.0);
  ros::param::set("/mux_b9/trigger", std::string("sideways"));
  const test::NodeRun run = test::runNode("servo_mux", "mux_b9");
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_NE(run.output.find("2 bad parameters"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("/mux_b9/rate = -5"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("/mux_b9/trigger = sideways"), std::string::npos) << run.output;
}

TEST(ServoMuxBadParams, GoodParametersStart) {
  // The control case: the same runner with valid parameters sees the node come up (then kills it).
  ros::param::set("/mux_good/trigger", std::string("timer"));
  test::expectStarts("servo_mux", "mux_good", "trigger timer");
}

}  // namespace
}  // namespace asc_fish

int main(int argc, char** argv) { return asc_fish::test::rostestMain(argc, argv, "servo_mux_bad_params_test"); }

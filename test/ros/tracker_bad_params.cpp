// tracker_odom and tank_tracker refuse a bad parameter naming it and its value, before they
// subscribe; the same runner with good parameters sees them start.
#include <gtest/gtest.h>
#include <ros/ros.h>

#include "node_runner.h"
#include "rostest_support.h"

namespace asc_fish {
namespace {

const test::Refusals odomRefused{"tracker_odom", "fish/odom from"};
const test::Refusals tankRefused{"tank_tracker", "fish/tracker_pose at"};

TEST(TrackerBadParams, TrackerOdomSource) {
  odomRefused("tod_b1", "source", std::string("camera"), "source = 'camera' is neither 'pose' nor 'tf'");
  // ~source:=tf needs the tracked frame.
  odomRefused("tod_b2", "source", std::string("tf"), "tf_child is required");
}
TEST(TrackerBadParams, TrackerOdomFilter) {
  odomRefused("tod_b3", "window", -0.1, "window = -0.1 is out of range");
  odomRefused("tod_b4", "fit_order", 3, "fit_order = 3 is out of range");
  odomRefused("tod_b5", "marker_x", 5.0, "marker_x = 5 is out of range");
  odomRefused("tod_b6", "timeout", std::string("soon"), "timeout has the wrong type");
  odomRefused("tod_b7", "acquire_poses", 1, "acquire_poses = 1 is out of range");
  odomRefused("tod_b8", "max_speed", 0.0, "max_speed = 0 is out of range");
}
TEST(TrackerBadParams, TankTracker) {
  tankRefused("tank_b1", "rate", 0.0, "rate = 0 is out of range");
  tankRefused("tank_b2", "dropout_probability", 1.0, "dropout_probability = 1 is out of range");
  tankRefused("tank_b3", "latency", -0.01, "latency = -0.01 is out of range");
  tankRefused("tank_b4", "position_noise", std::string("small"), "position_noise has the wrong type");
  tankRefused("tank_b5", "seed", -1, "seed = -1 is out of range");
}

TEST(TrackerBadParams, GoodParametersStart) {
  ros::param::set("/tod_good/source", std::string("tf"));
  ros::param::set("/tod_good/tf_child", std::string("tag_0"));
  ros::param::set("/tod_good/marker_x", -0.05);
  test::expectStarts("tracker_odom", "tod_good", "fish/odom from tf world -> tag_0");
  ros::param::set("/tank_good/rate", 30.0);
  test::expectStarts("tank_tracker", "tank_good", "fish/tracker_pose at 30.0 Hz");
}

}  // namespace
}  // namespace asc_fish

int main(int argc, char** argv) { return asc_fish::test::rostestMain(argc, argv, "tracker_bad_params_test"); }

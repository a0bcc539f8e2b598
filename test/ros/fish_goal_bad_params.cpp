// fish_goal refuses a bad ~retries (negative, a double, not a number), ~on_done, ~tank,
// ~fence_margin, ~pose_timeout and ~hold_radius, and a route that is not inside the tank, naming the parameter,
// before it publishes a goal.
#include <gtest/gtest.h>
#include <ros/ros.h>

#include "node_runner.h"
#include "rostest_support.h"

namespace asc_fish {
namespace {

const test::Refusals expectRefused{"fish_goal", "in force"};

// A route of two waypoints on ~path for node `name`.
void setRoute(const std::string& name) {
  XmlRpc::XmlRpcValue route;
  route.setSize(2);
  for (int i = 0; i < 2; ++i) {
    route[i].setSize(2);
    route[i][0] = 1.0 + i;
    route[i][1] = 0.0;
  }
  ros::param::set("/" + name + "/path", route);
}

TEST(FishGoalBadParams, NegativeRetries) {
  setRoute("goal_b1");
  expectRefused("goal_b1", "retries", -1, "retries = -1");
}
TEST(FishGoalBadParams, RetriesNotAnInteger) {
  setRoute("goal_b2");
  expectRefused("goal_b2", "retries", 1.5, "retries = 1.5 is a double where an integer is expected");
  setRoute("goal_b3");
  expectRefused("goal_b3", "retries", std::string("once"), "has the wrong type");
}

TEST(FishGoalBadParams, OnDoneIsStopHoldOrContinue) {
  setRoute("goal_d1");
  expectRefused("goal_d1", "on_done", std::string("foo"), "on_done = 'foo' must be stop, hold or continue");
  setRoute("goal_d2");
  expectRefused("goal_d2", "hold_radius", 0.0, "hold_radius = 0 is out of range");
}

TEST(FishGoalBadParams, ABadTankIsNamed) {
  setRoute("goal_t1");
  expectRefused("goal_t1", "tank", std::string("0 5 -1"), "tank = '0 5 -1' must be four numbers");
  setRoute("goal_t2");
  expectRefused("goal_t2", "tank", std::string("5 0 -1 1"), "x_min < x_max");
  setRoute("goal_t3");
  ros::param::set("/goal_t3/tank", std::string("-1 5 -1 1"));
  expectRefused("goal_t3", "fence_margin", 1.0, "fence_margin = 1 leaves nothing of the tank");
  setRoute("goal_t4");
  expectRefused("goal_t4", "fence_margin", -0.1, "fence_margin = -0.1 is out of range");
  setRoute("goal_t5");
  expectRefused("goal_t5", "pose_timeout", 0.0, "pose_timeout = 0 is out of range");
}

TEST(FishGoalBadParams, ARouteOutsideTheTankIsRefused) {
  // The route's second waypoint (2, 0) is 0.5 m from x_max = 2.5, the margin 0.6.
  setRoute("goal_f1");
  ros::param::set("/goal_f1/fence_margin", 0.6);
  expectRefused("goal_f1", "tank", std::string("-1 2.5 -1 1"), "target 2 (2, 0) is not inside the tank '-1 2.5 -1 1' with 0.6 m");
}

TEST(FishGoalBadParams, GoodRetriesStart) {
  // The control case: the same runner with valid parameters sees the route come up (then stops it).
  setRoute("goal_good");
  ros::param::set("/goal_good/retries", 2);
  test::expectStarts("fish_goal", "goal_good", "waypoint 0 of 2 in force");
  // With a fence the route fits in.
  setRoute("goal_good_fenced");
  ros::param::set("/goal_good_fenced/tank", std::string("-1 3 -1 1"));
  ros::param::set("/goal_good_fenced/on_done", std::string("hold"));
  test::expectStarts("fish_goal", "goal_good_fenced", "geofence: the tank '-1 3 -1 1' with 0.6 m to each wall");
}

}  // namespace
}  // namespace asc_fish

int main(int argc, char** argv) { return asc_fish::test::rostestMain(argc, argv, "fish_goal_bad_params_test"); }

// fish_goal refuses a bad ~retries (negative, a double, not a number) naming it, before it
// publishes a goal.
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

TEST(FishGoalBadParams, GoodRetriesStart) {
  // The control case: the same runner with valid parameters sees the route come up (then stops it).
  setRoute("goal_good");
  ros::param::set("/goal_good/retries", 2);
  test::expectStarts("fish_goal", "goal_good", "waypoint 0 of 2 in force");
}

}  // namespace
}  // namespace asc_fish

int main(int argc, char** argv) { return asc_fish::test::rostestMain(argc, argv, "fish_goal_bad_params_test"); }

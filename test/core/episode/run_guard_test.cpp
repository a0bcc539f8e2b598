// RunGuard: what a run does after its route (on_done stop / hold / continue) and near a wall (the
// geofence), decided on the nose's positions.
#include "asc_fish/core/episode/run_guard.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace asc_fish {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

const Eigen::Vector2d kTarget(4.0, 0.0);

RunGuardConfig onDone(OnDone d) {
  RunGuardConfig c;
  c.on_done = d;
  return c;
}

RunGuardConfig fenced(OnDone d = OnDone::kContinue) {
  RunGuardConfig c = onDone(d);
  c.fenced = true;
  c.fence = parseTankWalls("-0.5 5 -1 1");
  c.fence_margin = 0.3;
  return c;
}

TEST(RunGuard, OnDoneIsOneOfThreeWordsElseNamed) {
  EXPECT_EQ(parseOnDone("stop"), OnDone::kStop);
  EXPECT_EQ(parseOnDone("hold"), OnDone::kHold);
  EXPECT_EQ(parseOnDone("continue"), OnDone::kContinue);
  for (const char* bad : {"foo", "", "Stop", "stop "}) {
    EXPECT_THAT([&] { parseOnDone(bad, "~on_done"); },
                ThrowsMessage<std::invalid_argument>(HasSubstr("~on_done = '" + std::string(bad) + "' must be stop, hold or continue")));
  }
  for (OnDone d : {OnDone::kStop, OnDone::kHold, OnDone::kContinue}) EXPECT_EQ(parseOnDone(toString(d)), d);
}

TEST(RunGuard, RefusesABadConfigNamingTheParameter) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double r : {0.0, -0.1, nan, std::numeric_limits<double>::infinity()}) {
    RunGuardConfig c;
    c.hold_radius = r;
    EXPECT_THAT([&] { RunGuard g(c); }, ThrowsMessage<std::invalid_argument>(HasSubstr("hold_radius"))) << r;
  }
  for (double m : {-0.01, nan, 1.0 /* 2 m of a 2 m wide tank */}) {
    RunGuardConfig c = fenced();
    c.fence_margin = m;
    EXPECT_THAT([&] { RunGuard g(c); }, ThrowsMessage<std::invalid_argument>(HasSubstr("fence_margin"))) << m;
  }
  RunGuardConfig c = fenced();
  c.fence.x_max = c.fence.x_min;  // empty
  EXPECT_THAT([&] { RunGuard g(c); }, ThrowsMessage<std::invalid_argument>(HasSubstr("tank")));
  c.fenced = false;  // no fence: its rectangle is not looked at
  EXPECT_NO_THROW(RunGuard{c});
}

TEST(RunGuard, StopAfterTheRouteStaysStoppedWhileTheFishGlides) {
  RunGuard g(onDone(OnDone::kStop));
  EXPECT_FALSE(g.update({1.0, 0.0}, 0.0, false, kTarget));
  EXPECT_FALSE(g.stopped());
  EXPECT_EQ(g.state(), RunState::kFollowing);
  ASSERT_TRUE(g.update({3.95, 0.0}, 0.0, true, kTarget));
  EXPECT_TRUE(g.stopped());
  EXPECT_THAT(g.message(), HasSubstr("on_done stop"));
  EXPECT_THAT(g.message(), HasSubstr("(4.00, 0.00)"));
  // The glide carries it past the waypoint, and farther: still stopped, nothing new to say.
  for (double x : {4.1, 4.3, 6.0}) {
    EXPECT_FALSE(g.update({x, 0.0}, 0.0, true, kTarget));
    EXPECT_TRUE(g.stopped());
  }
  g.restart();
  EXPECT_FALSE(g.stopped());
  EXPECT_EQ(g.state(), RunState::kFollowing);
}

TEST(RunGuard, ContinueNeverStops) {
  RunGuard g(onDone(OnDone::kContinue));
  ASSERT_TRUE(g.update({3.95, 0.0}, 0.0, true, kTarget));
  EXPECT_EQ(g.state(), RunState::kContinuing);
  for (double x : {4.5, 7.0, 100.0}) {
    g.update({x, 0.0}, 0.0, true, kTarget);
    EXPECT_FALSE(g.stopped());
  }
}

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

TEST(RunGuard, HoldStopsInsideTheRadiusAndSwimsBackFromOutsideTowardsAWaypointAhead) {
  RunGuardConfig c = onDone(OnDone::kHold);
  c.hold_radius = 0.4;
  RunGuard g(c);
  ASSERT_TRUE(g.update({3.95, 0.0}, 0.0, true, kTarget));
  EXPECT_EQ(g.state(), RunState::kHolding);
  EXPECT_TRUE(g.stopped());
  EXPECT_FALSE(g.update({4.39, 0.0}, 0.0, true, kTarget));  // glided on, still inside
  EXPECT_TRUE(g.stopped());
  // Glided out, heading away from the waypoint: a forward-swimming controller cannot go back.
  ASSERT_TRUE(g.update({4.41, 0.0}, 0.0, true, kTarget));
  EXPECT_EQ(g.state(), RunState::kHolding);
  EXPECT_THAT(g.message(), HasSubstr("180 deg off the heading"));
  EXPECT_THAT(g.message(), HasSubstr("stays stopped"));
  EXPECT_FALSE(g.update({4.45, 0.0}, 0.0, true, kTarget));  // said once
  EXPECT_FALSE(g.update({4.45, 0.0}, kPi - 70 * kDeg, true, kTarget));  // 70 deg off: not yet
  EXPECT_TRUE(g.stopped());
  // Turned (a current, an operator): the waypoint ahead, the controller swims back.
  ASSERT_TRUE(g.update({4.45, 0.0}, kPi - 50 * kDeg, true, kTarget));
  EXPECT_EQ(g.state(), RunState::kReturning);
  EXPECT_FALSE(g.stopped());
  EXPECT_THAT(g.message(), HasSubstr("swimming back"));
  // Between half the radius and the radius, and up to 90 deg off, it keeps swimming.
  EXPECT_FALSE(g.update({4.3, 0.0}, kPi - 85 * kDeg, true, kTarget));
  EXPECT_FALSE(g.update({4.0, 0.25}, -kPi / 2, true, kTarget));
  EXPECT_FALSE(g.stopped());
  ASSERT_TRUE(g.update({4.0, 0.19}, -kPi / 2, true, kTarget));
  EXPECT_EQ(g.state(), RunState::kHolding);
  EXPECT_TRUE(g.stopped());
  EXPECT_NEAR(g.distance(), 0.19, 1e-12);
  EXPECT_NEAR(g.bearing(), 0.0, 1e-12);
}

TEST(RunGuard, HoldStopsWhenTheWaypointFallsBehindWhileSwimmingBack) {
  RunGuardConfig c = onDone(OnDone::kHold);
  c.hold_radius = 0.3;
  RunGuard g(c);
  g.update({3.95, 0.0}, 0.0, true, kTarget);
  ASSERT_TRUE(g.update({4.5, 0.0}, kPi, true, kTarget));
  ASSERT_EQ(g.state(), RunState::kReturning);
  // It swims past the waypoint's side: more than 90 deg off, stopped, gliding.
  ASSERT_TRUE(g.update({3.9, 0.35}, kPi, true, kTarget));
  EXPECT_EQ(g.state(), RunState::kHolding);
  EXPECT_THAT(g.message(), HasSubstr("passed or abeam"));
  // A heading the tracker does not give counts as not ahead.
  RunGuard n(c);
  n.update({3.95, 0.0}, 0.0, true, kTarget);
  n.update({4.5, 0.0}, std::numeric_limits<double>::quiet_NaN(), true, kTarget);
  EXPECT_EQ(n.state(), RunState::kHolding);
}

TEST(RunGuard, TheFenceStopsBeforeTheWallNamingItAndLatches) {
  RunGuard g(fenced());
  EXPECT_FALSE(g.update({4.69, 0.0}, 0.0, false, kTarget));  // 0.31 m from x_max
  EXPECT_FALSE(g.stopped());
  EXPECT_NEAR(g.clearance(), 0.31, 1e-12);
  ASSERT_TRUE(g.update({4.71, 0.0}, 0.0, false, kTarget));
  EXPECT_EQ(g.state(), RunState::kFenced);
  EXPECT_TRUE(g.stopped());
  EXPECT_EQ(g.wall(), "x_max");
  EXPECT_THAT(g.message(), HasSubstr("wall x_max (x = 5)"));
  EXPECT_THAT(g.message(), HasSubstr("0.29 m"));
  EXPECT_THAT(g.message(), HasSubstr("until a new route"));
  // Latched: back inside (an operator carried it, the glide bounced) it stays stopped.
  EXPECT_FALSE(g.update({2.0, 0.0}, 0.0, false, kTarget));
  EXPECT_TRUE(g.stopped());
  g.restart();
  EXPECT_FALSE(g.stopped());
  EXPECT_TRUE(g.wall().empty());
  EXPECT_FALSE(g.update({2.0, 0.0}, 0.0, false, kTarget));
  EXPECT_FALSE(g.stopped());
}

TEST(RunGuard, AFishStillAtTheWallAfterARestartIsStoppedAgainAtOnce) {
  RunGuard g(fenced(OnDone::kStop));
  g.update({0.0, 0.8}, 0.0, false, kTarget);
  ASSERT_EQ(g.wall(), "y_max");
  g.restart();
  ASSERT_TRUE(g.update({0.0, 0.8}, 0.0, false, kTarget));
  EXPECT_EQ(g.state(), RunState::kFenced);
}

TEST(RunGuard, EachWallIsNamed) {
  const struct {
    Eigen::Vector2d nose;
    const char* wall;
  } cases[] = {{{-0.3, 0.0}, "x_min"}, {{4.8, 0.0}, "x_max"}, {{2.0, -0.75}, "y_min"}, {{2.0, 0.9}, "y_max"},
               {{6.0, 0.0}, "x_max"} /* already outside */};
  for (const auto& k : cases) {
    RunGuard g(fenced());
    ASSERT_TRUE(g.update(k.nose, 0.0, false, kTarget)) << k.wall;
    EXPECT_EQ(g.wall(), k.wall);
  }
}

TEST(RunGuard, TheFenceWinsOverHoldAndContinue) {
  RunGuardConfig c = fenced(OnDone::kHold);
  c.hold_radius = 0.3;
  c.fence = parseTankWalls("-0.5 4.6 -1 1");
  RunGuard near_wall(c);
  near_wall.update({3.95, 0.0}, 0.0, true, kTarget);
  near_wall.update({4.2, 0.0}, 0.0, true, kTarget);
  near_wall.update({4.31, 0.0}, 0.0, true, kTarget);  // 0.29 m from x_max = 4.6
  EXPECT_EQ(near_wall.state(), RunState::kFenced);
  RunGuard on(fenced(OnDone::kContinue));
  on.update({3.95, 0.0}, 0.0, true, kTarget);
  ASSERT_EQ(on.state(), RunState::kContinuing);
  on.update({4.75, 0.0}, 0.0, true, kTarget);
  EXPECT_EQ(on.state(), RunState::kFenced);
  EXPECT_TRUE(on.stopped());
}

TEST(RunGuard, WithAFenceNoPoseMeansStoppedUntilTheNextOne) {
  RunGuard g(fenced(OnDone::kContinue));
  EXPECT_FALSE(g.poseAge(0.9));
  EXPECT_FALSE(g.stopped());
  // Before the first pose (the tracker not up yet) and after the tracker stops.
  ASSERT_TRUE(g.poseAge(std::numeric_limits<double>::infinity()));
  EXPECT_TRUE(g.stopped());
  EXPECT_TRUE(g.poseLost());
  EXPECT_THAT(g.message(), HasSubstr("no pose on fish/odom for ever"));
  ASSERT_TRUE(g.update({1.0, 0.0}, 0.0, false, kTarget));
  EXPECT_FALSE(g.stopped());
  EXPECT_THAT(g.message(), HasSubstr("a pose again"));
  ASSERT_TRUE(g.poseAge(1.5));
  EXPECT_THAT(g.message(), HasSubstr("for 1.50 s"));
  EXPECT_FALSE(g.poseAge(3.0));  // said once
  EXPECT_TRUE(g.stopped());
  // The pose that comes back is judged as any other: near the wall it is a fence stop, latched.
  ASSERT_TRUE(g.update({4.8, 0.0}, 0.0, false, kTarget));
  EXPECT_EQ(g.state(), RunState::kFenced);
  EXPECT_FALSE(g.poseLost());
  EXPECT_TRUE(g.stopped());
  // Without a fence the age of the pose is not the guard's business (the route waits for poses).
  RunGuard open(onDone(OnDone::kStop));
  EXPECT_FALSE(open.poseAge(100.0));
  EXPECT_FALSE(open.stopped());
  // A bad timeout is named.
  RunGuardConfig c = fenced();
  c.pose_timeout = 0.0;
  EXPECT_THAT([&] { RunGuard b(c); }, ThrowsMessage<std::invalid_argument>(HasSubstr("pose_timeout")));
}

TEST(RunGuard, ANonFiniteNoseChangesNothing) {
  RunGuard g(fenced(OnDone::kStop));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(g.update({nan, 0.0}, 0.0, true, kTarget));
  EXPECT_FALSE(g.update({4.0, std::numeric_limits<double>::infinity()}, 0.0, true, kTarget));
  EXPECT_EQ(g.state(), RunState::kFollowing);
  EXPECT_TRUE(std::isinf(RunGuard(onDone(OnDone::kStop)).clearance()));
}

}  // namespace
}  // namespace asc_fish

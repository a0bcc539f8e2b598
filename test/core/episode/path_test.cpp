// Paths by sub-goals: waypoint checks, the follower the graph runs, a Rollout that goes on from
// where another ended, and runPath's hand-overs.
#include "asc_fish/core/episode/path.h"

#include <gtest/gtest.h>

#include <cmath>

#include "asc_fish/core/episode/path_rollout.h"
#include "asc_fish/core/episode/rollout.h"

namespace asc_fish {
namespace {

const std::string kConfig = std::string(ASC_FISH_SOURCE_DIR) + "/config/";

std::string refusal(const Eigen::Vector2d& start, const std::vector<Eigen::Vector2d>& w, double radius) {
  try {
    validateWaypoints(start, w, radius, "path 'p': ");
  } catch (const TaskError& e) {
    return e.what();
  }
  return "";
}

TEST(PathCheck, RefusesBadPathsNamingTheWaypoint) {
  const Eigen::Vector2d o(0, 0);
  EXPECT_EQ(refusal(o, {{1, 0}, {2, 0}}, 0.1), "");
  EXPECT_NE(refusal(o, {}, 0.1).find("no waypoint"), std::string::npos);
  EXPECT_NE(refusal(o, {{1, 0}, {NAN, 0}}, 0.1).find("waypoint 1 is not finite"), std::string::npos);
  EXPECT_NE(refusal(o, {{1, 0}, {2, INFINITY}}, 0.1).find("waypoint 1 is not finite"), std::string::npos);
  EXPECT_NE(refusal(o, {{0.05, 0}, {2, 0}}, 0.1).find("waypoint 0 (0.05, 0) is within reach_radius"),
            std::string::npos);
  // A duplicate anywhere in the path, not only next to each other.
  const std::string dup = refusal(o, {{1, 0}, {2, 0}, {2, 1}, {1.05, 0}}, 0.1);
  EXPECT_NE(dup.find("waypoint 3 (1.05, 0) duplicates waypoint 0 (1, 0)"), std::string::npos) << dup;
  EXPECT_EQ(dup.rfind("path 'p': ", 0), 0u) << dup;
}

TEST(PathCheck, TaskFileAsPath) {
  TaskSpec t = loadTaskSpec(kConfig + "task_waypoints.yaml");
  EXPECT_NO_THROW(validatePath(t));
  t.targets.push_back(t.targets[1]);
  EXPECT_THROW(validatePath(t), TaskError);
  const TaskSpec s = segmentTask(loadTaskSpec(kConfig + "task_waypoints.yaml"), 2, Pose2D{2.5, 1.1, 1.0});
  EXPECT_EQ(s.name, "waypoints_segment2");
  ASSERT_EQ(s.targets.size(), 1u);
  EXPECT_EQ(s.targets[0], Eigen::Vector2d(2.5, 2.5));
  EXPECT_EQ(s.start.yaw, 1.0);
  EXPECT_THROW(segmentTask(t, 9, Pose2D{}), TaskError);
  // The segment's target within reach of where the previous waypoint was reached: refused.
  EXPECT_THROW(segmentTask(t, 1, Pose2D{2.45, 0.95, 0.0}), TaskError);
}

// The follower against the Tasks runPath runs: segment i's (segmentTask) from where the previous
// waypoint was reached or missed. (A Task of several targets starts each leg at the previous target
// instead, so its finish line for waypoint 2 here is crossed a few ticks apart.)
TEST(WaypointFollower, AdvancesAsSegmentTasksDo) {
  const TaskSpec spec = loadTaskSpec(kConfig + "task_waypoints.yaml");
  WaypointFollower f(Eigen::Vector2d(spec.start.x, spec.start.y), spec.targets, spec.reach_radius);
  int i = 0;
  Task segment(segmentTask(spec, i, spec.start));
  // A nose that walks the route, with a miss of waypoint 2 (it passes beside it).
  std::vector<Eigen::Vector2d> route = {{0, 0}, {1.5, 0}, {2.5, 1}, {2.9, 2.6}, {1.5, 3.5}};
  FishState s;
  int steps = 0, missed = 0;
  bool done = false;
  for (std::size_t leg = 1; leg < route.size() && !done; ++leg) {
    for (int k = 1; k <= 200 && !done; ++k) {
      const Eigen::Vector2d p = route[leg - 1] + (route[leg] - route[leg - 1]) * (k / 200.0);
      s.pose.x = p.x();
      s.pose.y = p.y();
      s.time += 0.02;
      const TaskStep ts = segment.update(s, 0.02);
      const WaypointEvent e = f.update(p);
      EXPECT_EQ(ts.waypoint_reached, e == WaypointEvent::kReached) << "step " << steps;
      EXPECT_EQ(ts.waypoint_missed, e == WaypointEvent::kMissed) << "step " << steps;
      missed += ts.waypoint_missed;
      if (ts.done) {
        done = ++i == static_cast<int>(spec.targets.size());
        if (!done) segment = Task(segmentTask(spec, i, Pose2D{p.x(), p.y(), 0.0}));
        s.time = 0.0;
      }
      if (!done) {
        EXPECT_EQ(f.index(), i) << "step " << steps;
      }
      ++steps;
    }
  }
  EXPECT_TRUE(done);
  EXPECT_TRUE(f.done());
  EXPECT_EQ(missed, 1);
  EXPECT_EQ(f.reached(), 3);  // waypoint 2 missed
}

// A walk along x that crosses waypoint 0's finish line 0.5 m beside it, then (after the retry) comes
// back to it: with one retry the waypoint stays in force and its line is then taken from where it
// was missed; without, or once the retries are used, the miss hands over to the next waypoint.
std::vector<WaypointEvent> walk(WaypointFollower& f, const std::vector<Eigen::Vector2d>& corners) {
  std::vector<WaypointEvent> events;
  for (std::size_t leg = 1; leg < corners.size(); ++leg) {
    for (int k = 1; k <= 100; ++k) {
      const WaypointEvent e = f.update(corners[leg - 1] + (corners[leg] - corners[leg - 1]) * (k / 100.0));
      if (e != WaypointEvent::kNone) events.push_back(e);
    }
  }
  return events;
}

TEST(WaypointFollower, RetriesAMissedWaypointFromWhereItWasMissed) {
  const std::vector<Eigen::Vector2d> w = {{2, 0}, {2, 2}};
  const Eigen::Vector2d o(0, 0);
  // Beside waypoint 0, then past the line x = 2; back down to it; then up to waypoint 1.
  const std::vector<Eigen::Vector2d> there = {{0, 0.5}, {2.2, 0.5}};
  const std::vector<Eigen::Vector2d> back = {{2.2, 0.5}, {2.0, 0.05}, {2.0, 1.9}};
  using E = WaypointEvent;

  WaypointFollower once(o, w, 0.2, 1);
  EXPECT_EQ(walk(once, there), (std::vector<E>{E::kRetry}));
  EXPECT_EQ(once.index(), 0);
  EXPECT_EQ(once.retries(), 1);
  EXPECT_GT(once.legStart().x(), 2.0);  // where the line x = 2 was crossed
  EXPECT_NEAR(once.legStart().y(), 0.5, 1e-12);
  EXPECT_EQ(walk(once, back), (std::vector<E>{E::kReached, E::kReached}));
  EXPECT_TRUE(once.done());
  EXPECT_EQ(once.reached(), 2);
  EXPECT_EQ(once.totalRetries(), 1);

  WaypointFollower never(o, w, 0.2);
  EXPECT_EQ(walk(never, there), (std::vector<E>{E::kMissed}));
  EXPECT_EQ(never.index(), 1);
  EXPECT_EQ(never.retries(), 0);

  // The retry's finish line is the line through waypoint 0 across the leg from the miss (about
  // y = 0 here): swimming on past it beside the waypoint misses it again, and with no retry left the
  // follower hands over.
  WaypointFollower twice(o, w, 0.2, 1);
  walk(twice, there);
  EXPECT_EQ(walk(twice, {{2.2, 0.5}, {2.4, -0.5}}), (std::vector<E>{E::kMissed}));
  EXPECT_EQ(twice.index(), 1);
  EXPECT_EQ(twice.reached(), 0);
  EXPECT_EQ(twice.totalRetries(), 1);

  // The last waypoint missed with a retry left stays in force too; without, the route is done.
  WaypointFollower last(o, {{2, 0}}, 0.2, 2);
  EXPECT_EQ(walk(last, there), (std::vector<E>{E::kRetry}));
  EXPECT_FALSE(last.done());
}

TEST(WaypointFollower, RefusesNegativeRetriesNamingThem) {
  try {
    WaypointFollower f(Eigen::Vector2d(0, 0), {{1, 0}}, 0.2, -1);
    ADD_FAILURE() << "accepted retries_after_miss = -1";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("retries_after_miss = -1"), std::string::npos) << e.what();
  }
}

TEST(RandomPath, SeededValidAndWithinTheRanges) {
  RandomPathOptions o;
  o.first_bearing = M_PI;
  int turns_left = 0, turns_right = 0;
  for (int k = 0; k < 50; ++k) {
    const TaskSpec t = randomPath(o, 7, k);
    EXPECT_NO_THROW(validatePath(t));
    EXPECT_GE(t.targets.size(), 3u);
    EXPECT_LE(t.targets.size(), 5u);
    Eigen::Vector2d prev(0, 0), prev_dir(0, 0);
    for (const Eigen::Vector2d& w : t.targets) {
      const double leg = (w - prev).norm();
      EXPECT_GE(leg, o.leg_min - 1e-12);
      EXPECT_LE(leg, o.leg_max + 1e-12);
      const Eigen::Vector2d dir = (w - prev) / leg;
      if (prev_dir.norm() > 0) (prev_dir.x() * dir.y() - prev_dir.y() * dir.x() > 0 ? turns_left : turns_right)++;
      prev_dir = dir;
      prev = w;
    }
    // The same (seed, k), the same path; another seed, another one.
    EXPECT_EQ(randomPath(o, 7, k).targets, t.targets);
    EXPECT_NE(randomPath(o, 8, k).targets, t.targets);
  }
  EXPECT_GT(turns_left, 20);
  EXPECT_GT(turns_right, 20);
}

class PathRolloutTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { sim_ = new FishSim(defaultModelPath()); }
  static void TearDownTestSuite() { delete sim_; }
  static TaskSpec straightPath() {
    TaskSpec t = loadTaskSpec(kConfig + "task1.yaml");
    t.name = "straight";
    t.targets = {{1.0, 0.0}, {2.0, 0.0}};
    t.reach_radius = 0.2;
    return t;
  }
  static FishSim* sim_;
  const CpgParams hand_ = loadCpgParams(kConfig + "cpg_hand_gait.yaml");
};
FishSim* PathRolloutTest::sim_ = nullptr;

// A segment that goes on from where the previous one reached its waypoint is the same episode as
// one that never stopped: the simulator, the CPG and the mux carry on.
TEST_F(PathRolloutTest, GoingOnEqualsNeverStopping) {
  const TaskSpec path = straightPath();
  Rollout whole(*sim_, path);
  Rollout::Options wo;
  wo.record_trajectory = true;
  int reached_at = -1;
  wo.on_tick = [&](const RolloutTick& t) {
    if (t.task.waypoint_reached && t.task.target_index == 0) reached_at = t.step;
  };
  const RolloutResult w = whole.run(hand_, wo);
  ASSERT_TRUE(w.metrics.success);
  ASSERT_GT(reached_at, 0);

  Rollout first(*sim_, segmentTask(path, 0, path.start));
  Rollout::Options o;
  o.capture_end = true;
  o.record_trajectory = true;
  const RolloutResult a = first.run(hand_, o);
  ASSERT_EQ(a.metrics.reason, DoneReason::kReachedTarget);
  ASSERT_TRUE(a.end);
  EXPECT_EQ(a.metrics.steps, reached_at + 1);
  Rollout second(*sim_, segmentTask(path, 1, a.end->pose));
  Rollout::Options o2;
  o2.start = a.end.get();
  o2.record_trajectory = true;
  const RolloutResult b = second.run(hand_, o2);
  ASSERT_TRUE(b.metrics.success);
  ASSERT_EQ(static_cast<int>(w.trajectory.size()), reached_at + 1 + static_cast<int>(b.trajectory.size()));
  for (std::size_t k = 0; k < b.trajectory.size(); ++k) {
    const TrajectoryRow& x = w.trajectory[reached_at + 1 + k];
    const TrajectoryRow& y = b.trajectory[k];
    ASSERT_NEAR(x.state.pose.x, y.state.pose.x, 1e-12) << "tick " << k;
    ASSERT_NEAR(x.state.pose.y, y.state.pose.y, 1e-12) << "tick " << k;
    ASSERT_NEAR(x.state.pose.yaw, y.state.pose.yaw, 1e-12) << "tick " << k;
    ASSERT_LT((x.state.q - y.state.q).cwiseAbs().maxCoeff(), 1e-12) << "tick " << k;
    ASSERT_LT((x.command - y.command).cwiseAbs().maxCoeff(), 1e-12) << "tick " << k;
    // Time and energy are the segment's own.
    ASSERT_NEAR(x.state.time - w.trajectory[reached_at + 1].state.time, y.state.time, 1e-9);
  }
  EXPECT_NEAR(w.metrics.energy_j, a.metrics.energy_j + b.metrics.energy_j, 1e-9);

  // runPath is the same chain.
  const PathRunResult p = runPath(*sim_, path, {{hand_, nullptr}, {hand_, nullptr}}, true);
  EXPECT_TRUE(p.success);
  EXPECT_EQ(p.reached, 2);
  EXPECT_NEAR(p.energy_j, w.metrics.energy_j, 1e-9);
  ASSERT_EQ(p.trajectory.size(), w.trajectory.size());
  EXPECT_NEAR(p.trajectory.back().state.pose.x, w.trajectory.back().state.pose.x, 1e-12);
  EXPECT_NEAR(p.trajectory.back().state.time, w.trajectory.back().state.time, 1e-9);
  EXPECT_EQ(p.rate_limited_ticks, 0);
}

TEST_F(PathRolloutTest, StartStateMustBeTheTasksStart) {
  const TaskSpec path = straightPath();
  Rollout first(*sim_, segmentTask(path, 0, path.start));
  Rollout::Options o;
  o.capture_end = true;
  const RolloutResult a = first.run(hand_, o);
  ASSERT_TRUE(a.end);
  Pose2D elsewhere = a.end->pose;
  elsewhere.x -= 0.1;
  Rollout second(*sim_, segmentTask(path, 1, elsewhere));
  Rollout::Options o2;
  o2.start = a.end.get();
  EXPECT_THROW(second.run(hand_, o2), std::invalid_argument);
}

// A switch of segment changes only the CPG's targets: the command stays continuous and the mux's
// rate limit never binds, even for a new gait of another frequency, amplitude and offset.
TEST_F(PathRolloutTest, SwitchNeverBindsTheRateLimit) {
  TaskSpec path = straightPath();
  path.targets = {{1.0, 0.0}, {1.8, 0.6}};
  path.reach_radius = 0.25;
  CpgParams turn = hand_;
  // Its own peak joint speed (2 pi f A = 4.7 rad/s) is within the rated 6 rad/s, so whatever binds
  // would be the switch.
  turn.frequency = JointVector::Constant(1.5);
  turn.amplitude = JointVector(0.25, 0.3, 0.4, 0.5);
  turn.offset = JointVector::Constant(0.08);
  const PathRunResult p = runPath(*sim_, path, {{hand_, nullptr}, {turn, nullptr}}, false);
  ASSERT_GE(p.segments.size(), 2u);
  EXPECT_EQ(p.rate_limited_ticks, 0);
  // The count does see a rate limit that binds: the same path through servos of 1 rad/s.
  ServoMuxConfig slow;
  slow.limits.max_speed = JointVector::Constant(1.0);
  EXPECT_GT(runPath(*sim_, path, {{hand_, nullptr}, {turn, nullptr}}, false, slow).rate_limited_ticks, 100);
}

// A new compensator after a switch fades in from the compensation in force: from +K_l to the new
// policy's -K_l over 0.2 s, never a jump of 2 K_l in one tick.
TEST_F(PathRolloutTest, CompensationFadesInAfterASwitch) {
  const TaskSpec path = straightPath();
  Rollout first(*sim_, segmentTask(path, 0, path.start));
  Rollout::Options o;
  o.capture_end = true;
  o.compensator = [](const FishState&, const Eigen::Vector2d&, const JointVector&) {
    return JointVector::Constant(0.03);
  };
  const RolloutResult a = first.run(hand_, o);
  ASSERT_TRUE(a.end);
  EXPECT_EQ(a.end->compensation, JointVector::Constant(0.03));
  Rollout second(*sim_, segmentTask(path, 1, a.end->pose));
  Rollout::Options o2;
  o2.start = a.end.get();
  o2.compensator = [](const FishState&, const Eigen::Vector2d&, const JointVector&) {
    return JointVector::Constant(-0.03);
  };
  std::vector<JointVector> u;
  o2.on_tick = [&](const RolloutTick& t) { u.push_back(t.compensation); };
  second.run(hand_, o2);
  ASSERT_GT(u.size(), 20u);
  EXPECT_NEAR(u[0](0), 0.03, 1e-12);
  for (std::size_t k = 1; k < u.size(); ++k) {
    EXPECT_LE((u[k] - u[k - 1]).cwiseAbs().maxCoeff(), 0.06 * 0.02 / kSwitchFadeSeconds + 1e-12) << "tick " << k;
  }
  EXPECT_NEAR(u[10](0), -0.03, 1e-12);  // 0.2 s after the switch: the new policy alone
  EXPECT_NEAR(u[5](0), 0.0, 1e-12);
}

TEST_F(PathRolloutTest, RefusesAPolicyCountThatIsNotTheWaypoints) {
  EXPECT_THROW(runPath(*sim_, straightPath(), {{hand_, nullptr}}, false), std::invalid_argument);
}

}  // namespace
}  // namespace asc_fish

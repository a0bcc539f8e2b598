// EpisodeMetrics from synthetic episodes whose numbers are known by hand.
#include "asc_fish/core/episode/episode_metrics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace asc_fish {
namespace {

TaskSpec straight() {
  TaskSpec t;
  t.targets = {{4.0, 0.0}};
  t.reach_radius = 0.1;
  t.time_limit = 100.0;
  t.reward = {0.22, 0.05};
  return t;
}

// Swims along `dir` at `speed` with 1 W until the task ends or `seconds` pass.
EpisodeMetrics swim(Task& task, double speed, Eigen::Vector2d dir, double seconds) {
  const double dt = 0.02;
  task.reset();
  EpisodeMetricsRecorder rec(task);
  rec.reset(FishState{});
  for (int k = 1; k <= std::lround(seconds / dt); ++k) {
    FishState s;
    s.time = k * dt;
    s.pose.x = dir.x() * speed * s.time;
    s.pose.y = dir.y() * speed * s.time;
    s.pose.yaw = std::atan2(dir.y(), dir.x());
    s.v_forward = speed;
    s.energy = 1.0 * s.time;
    const TaskStep st = task.update(s, dt);
    rec.add(s, st);
    if (st.done) break;
  }
  return rec.metrics();
}

TEST(EpisodeMetrics, StraightSwimToTheTarget) {
  Task task(straight());
  const EpisodeMetrics m = swim(task, 0.2, {1.0, 0.0}, 100.0);
  // Reached when x >= 3.9: after 19.5 s, 975 ticks.
  EXPECT_TRUE(m.success);
  EXPECT_EQ(m.reason, DoneReason::kReachedTarget);
  EXPECT_EQ(m.steps, 975);
  EXPECT_NEAR(m.duration_s, 19.5, 1e-9);
  EXPECT_NEAR(m.progress_m, 3.9, 1e-9);
  EXPECT_NEAR(m.speed_mps, 0.2, 1e-9);
  EXPECT_NEAR(m.energy_j, 19.5, 1e-9);
  EXPECT_NEAR(m.energy_per_m, 19.5 / 3.9, 1e-9);
  EXPECT_NEAR(m.deviation_pct, 0.1 / 4.0 * 100.0, 1e-9);
  EXPECT_NEAR(m.distance_m, 3.9, 1e-9);
  // Every tick: cos 1 * min(0.2, 0.22) - 0.05 * 1 W = 0.15.
  EXPECT_NEAR(m.score, 0.15, 1e-9);
  EXPECT_NEAR(m.total_reward, 0.15 * 975, 1e-9);
  EXPECT_EQ(m.waypoints_reached, 1);
}

TEST(EpisodeMetrics, OffCourseUntilTheTimeLimit) {
  TaskSpec spec = straight();
  spec.time_limit = 10.0;
  Task task(spec);
  const Eigen::Vector2d dir = Eigen::Vector2d(2.0, 1.0).normalized();
  const EpisodeMetrics m = swim(task, std::sqrt(5.0) / 10.0, dir, 100.0);  // ends at (2, 1)
  EXPECT_FALSE(m.success);
  EXPECT_EQ(m.reason, DoneReason::kTimeLimit);
  EXPECT_EQ(m.steps, 500);
  EXPECT_NEAR(m.progress_m, 4.0 - std::sqrt(5.0), 1e-9);
  EXPECT_NEAR(m.speed_mps, (4.0 - std::sqrt(5.0)) / 10.0, 1e-9);
  EXPECT_NEAR(m.deviation_pct, std::sqrt(5.0) / 4.0 * 100.0, 1e-9);
  EXPECT_NEAR(m.energy_per_m, 10.0 / (4.0 - std::sqrt(5.0)), 1e-9);
  EXPECT_NEAR(m.distance_m, std::sqrt(5.0), 1e-9);
}

TEST(EpisodeMetrics, SwimmingAwayHasInfiniteEnergyPerMetre) {
  Task task(straight());
  const EpisodeMetrics m = swim(task, 0.1, {-1.0, 0.0}, 5.0);
  EXPECT_LT(m.progress_m, 0.0);
  EXPECT_LT(m.speed_mps, 0.0);
  EXPECT_TRUE(std::isinf(m.energy_per_m));
  EXPECT_GT(m.deviation_pct, 100.0);
  EXPECT_LT(m.score, 0.0);
}

TEST(EpisodeMetrics, WaypointProgressFollowsTheRoute) {
  TaskSpec spec = straight();
  spec.targets = {{1.0, 0.0}, {1.0, 1.0}};
  Task task(spec);
  EpisodeMetricsRecorder rec(task);
  rec.reset(FishState{});
  FishState s;
  s.time = 1.0;
  s.pose.x = 0.95;  // reaches target 0
  rec.add(s, task.update(s, 1.0));
  s.time = 2.0;
  s.pose = {1.0, 0.5, M_PI / 2};  // half way to the goal
  rec.add(s, task.update(s, 1.0));
  const EpisodeMetrics m = rec.metrics();
  EXPECT_NEAR(m.progress_m, 1.5, 1e-12);
  EXPECT_NEAR(m.deviation_pct, 0.5 / std::sqrt(2.0) * 100.0, 1e-12);
  EXPECT_EQ(m.waypoints_reached, 1);
  EXPECT_FALSE(m.success);
}

}  // namespace
}  // namespace asc_fish

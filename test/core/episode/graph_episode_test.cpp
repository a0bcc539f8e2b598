// GraphEpisode scores the states a graph reports as core Rollout scores its own episode: same ticks,
// same end, same position metrics; with the simulator's energy (/fish/energy) the same energy, and
// with the energy integrated here at the tick rate from efforts, below it, within 35 %.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "asc_fish/core/episode/graph_episode.h"
#include "asc_fish/core/episode/rollout.h"
#include "support/training_fixture.h"

using namespace asc_fish;

namespace {

TaskSpec shortTask() { return shortTask1(0.6, 8.0); }

// The in-process episode the graph's states are taken from.
RolloutResult recordedRollout() {
  FishSim sim(defaultModelPath());
  Rollout rollout(sim, shortTask());
  Rollout::Options o;
  o.record_trajectory = true;
  return rollout.run(handGaitParams(), o);
}

}  // namespace

TEST(GraphEpisode, ReproducesTheRolloutsMetricsFromTheReportedStates) {
  const RolloutResult r = recordedRollout();
  ASSERT_TRUE(r.metrics.success);

  GraphEpisode episode(shortTask());
  FishState first = r.trajectory.front().state;
  first.energy = 123.0;  // what the graph reports is ignored: it carries no energy
  episode.begin(first);
  for (size_t i = 1; i < r.trajectory.size() && !episode.done(); ++i) {
    FishState s = r.trajectory[i].state;
    s.energy = 0.0;
    EXPECT_TRUE(episode.add(s));
    EXPECT_FALSE(episode.add(s)) << "a repeated state must not be scored twice";
  }
  ASSERT_TRUE(episode.done());
  const EpisodeMetrics g = episode.metrics(), m = r.metrics;
  EXPECT_EQ(g.steps, m.steps);
  EXPECT_EQ(g.reason, m.reason);
  EXPECT_TRUE(g.success);
  EXPECT_DOUBLE_EQ(g.speed_mps, m.speed_mps);
  EXPECT_DOUBLE_EQ(g.deviation_pct, m.deviation_pct);
  EXPECT_DOUBLE_EQ(g.duration_s, m.duration_s);
  EXPECT_GT(g.energy_j, 0.0);
  // Sampled at the 50 Hz tick the power misses its peaks between ticks: measured 25 % low here.
  EXPECT_LT(g.energy_j, m.energy_j);
  EXPECT_GT(g.energy_j, 0.65 * m.energy_j);
  EXPECT_FALSE(episode.add(r.trajectory.back().state)) << "no tick after the end";
}

TEST(GraphEpisode, WithMeasuredEnergyTheEpisodesEnergyIsTheSimulatorsSinceTheFirstState) {
  const RolloutResult r = recordedRollout();
  ASSERT_TRUE(r.metrics.success);

  // The simulator's counter need not be zero at the episode's first state (a reset that came late).
  const double offset = 7.5;
  GraphEpisode episode(shortTask(), GraphEpisode::Energy::kMeasured);
  FishState first = r.trajectory.front().state;
  first.energy += offset;
  episode.begin(first);
  for (size_t i = 1; i < r.trajectory.size() && !episode.done(); ++i) {
    FishState s = r.trajectory[i].state;
    s.energy += offset;
    s.tau.setZero();  // efforts are not used
    EXPECT_TRUE(episode.add(s));
  }
  ASSERT_TRUE(episode.done());
  const EpisodeMetrics g = episode.metrics(), m = r.metrics;
  EXPECT_EQ(g.steps, m.steps);
  EXPECT_NEAR(g.energy_j, m.energy_j, 1e-12 * m.energy_j);
  EXPECT_NEAR(g.energy_per_m, m.energy_per_m, 1e-12 * m.energy_per_m);
  EXPECT_NEAR(g.score, m.score, 1e-12);
}

TEST(GraphEpisode, ANonFiniteStateEndsTheEpisodeAsDiverged) {
  GraphEpisode episode(shortTask());
  FishState s;
  episode.begin(s);
  s.time = 0.02;
  s.pose.x = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(episode.add(s));
  EXPECT_TRUE(episode.done());
  EXPECT_EQ(episode.metrics().reason, DoneReason::kDiverged);
  EXPECT_TRUE(std::isfinite(episode.metrics().speed_mps));
}

TEST(GraphEpisode, AbortEndsItAsDivergedAndStatesBeforeBeginAreIgnored) {
  GraphEpisode episode(shortTask());
  FishState s;
  s.time = 0.02;
  EXPECT_FALSE(episode.add(s));
  episode.begin(FishState{});
  episode.abort();
  EXPECT_TRUE(episode.done());
  EXPECT_EQ(episode.metrics().reason, DoneReason::kDiverged);
}

TEST(GraphEpisodeWalls, ANoseWithinTheMarginEndsTheEpisodeAsAMissNamingTheWall) {
  const RolloutResult r = recordedRollout();  // straight towards (0.6, 0)
  GraphEpisode open(shortTask(), GraphEpisode::Energy::kMeasured);
  GraphEpisode tank(shortTask(), GraphEpisode::Energy::kMeasured);
  tank.setWalls(TankWalls{-1.0, 0.5, -1.0, 1.0}, 0.2);  // the nose may not pass x = 0.3
  open.begin(r.trajectory.front().state);
  tank.begin(r.trajectory.front().state);
  double open_reward = 0.0;
  int expected_steps = -1;
  for (size_t i = 1; i < r.trajectory.size() && !tank.done(); ++i) {
    const FishState& s = r.trajectory[i].state;
    ASSERT_TRUE(open.add(s));
    open_reward += open.lastStep().reward.reward;
    ASSERT_TRUE(tank.add(s));
    if (s.pose.x > 0.3) expected_steps = static_cast<int>(i);
    else EXPECT_FALSE(tank.done()) << "ended inside the margin at x = " << s.pose.x;
  }
  ASSERT_TRUE(tank.done());
  const EpisodeMetrics m = tank.metrics();
  EXPECT_EQ(m.reason, DoneReason::kLeftTank);
  EXPECT_STREQ(toString(m.reason), "left_tank");
  EXPECT_FALSE(m.success);
  EXPECT_EQ(m.steps, expected_steps);
  EXPECT_DOUBLE_EQ(m.total_reward, open_reward) << "each tick scored as without walls";
  EXPECT_DOUBLE_EQ(m.score, open_reward / expected_steps) << "scored as a miss: the mean over its ticks";
  EXPECT_EQ(tank.lastStep().reason, DoneReason::kLeftTank);
  EXPECT_TRUE(tank.lastStep().done);
  const std::string why = tank.wallReason();
  EXPECT_NE(why.find("x_max wall (x = 0.5 m)"), std::string::npos) << why;
  EXPECT_NE(why.find("wall_margin 0.2 m"), std::string::npos) << why;
  EXPECT_TRUE(open.wallReason().empty());
  // A new episode forgets the wall it hit, keeps the walls.
  tank.begin(r.trajectory.front().state);
  EXPECT_TRUE(tank.wallReason().empty());
  EXPECT_FALSE(tank.done());
}

TEST(GraphEpisodeWalls, ReachingTheTargetOrDivergingIsNotAWall) {
  const RolloutResult r = recordedRollout();
  GraphEpisode tank(shortTask(), GraphEpisode::Energy::kMeasured);
  tank.setWalls(TankWalls{-1.0, 1.0, -1.0, 1.0}, 0.1);  // the target (0.6, 0) fits with its margin
  tank.begin(r.trajectory.front().state);
  for (size_t i = 1; i < r.trajectory.size() && !tank.done(); ++i) tank.add(r.trajectory[i].state);
  EXPECT_EQ(tank.metrics().reason, DoneReason::kReachedTarget);
  EXPECT_TRUE(tank.wallReason().empty());

  tank.begin(r.trajectory.front().state);
  FishState lost = r.trajectory[1].state;
  lost.pose.x = std::numeric_limits<double>::quiet_NaN();  // a NaN pose is "outside" every tank
  tank.add(lost);
  EXPECT_EQ(tank.metrics().reason, DoneReason::kDiverged);
  EXPECT_TRUE(tank.wallReason().empty());
}

TEST(GraphEpisodeWalls, BadWallsOrMarginAreRefusedByName) {
  GraphEpisode e(shortTask());
  EXPECT_THROW(e.setWalls(TankWalls{1.0, -1.0, -1.0, 1.0}, 0.1), std::invalid_argument);
  for (double bad : {-0.1, std::nan("")}) {
    try {
      e.setWalls(TankWalls{-1.0, 1.0, -1.0, 1.0}, bad);
      FAIL() << "margin " << bad << " accepted";
    } catch (const std::invalid_argument& ex) {
      EXPECT_NE(std::string(ex.what()).find("wall_margin"), std::string::npos) << ex.what();
    }
  }
}

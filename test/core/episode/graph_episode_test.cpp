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

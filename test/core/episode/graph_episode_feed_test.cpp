// GraphEpisodeFeed: the graph's messages become the ticks of a GraphEpisode as if the states had been
// given to it directly: paired by stamp in simulation (pre-reset states dropped, time from the
// reset), on a real fish the driver's joint states with a fresh tracker pose (a stale one skips the
// tick), an episode held until the operator is ready and not scored when it starts away from the
// task's start; a feed that gets nothing times out, and a stop ends the wait for the operator.
#include "asc_fish/core/episode/graph_episode_feed.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <chrono>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "support/training_fixture.h"

using namespace asc_fish;

namespace {

constexpr std::int64_t kTickNs = 20000000;  // 20 ms
constexpr std::int64_t kResetNs = 5000000000;

// Ends on its time limit after ten ticks of 20 ms.
TaskSpec tenTickTask() { return shortTask1(4.0, 0.2); }

FishState odomAt(double x) {
  FishState s;
  s.pose = {x, 0.0, 0.0};
  s.v_forward = s.vx_world = 0.1;
  return s;
}

FishState jointsMoving(double effort) {
  FishState s;
  s.q.setConstant(0.1);
  s.dq.setConstant(1.0);
  s.tau.setConstant(effort);
  return s;
}

// What the feed should hand the episode: odom's pose and velocities, joints' q, dq, tau.
FishState expected(double x, double effort, double time, double energy) {
  FishState s = jointsMoving(effort);
  const FishState o = odomAt(x);
  s.pose = o.pose;
  s.v_forward = o.v_forward;
  s.vx_world = o.vx_world;
  s.time = time;
  s.energy = energy;
  return s;
}

bool eventually(const std::function<bool()>& what) {
  for (int i = 0; i < 1000; ++i) {
    if (what()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

void expectSameMetrics(const EpisodeMetrics& got, const EpisodeMetrics& want) {
  EXPECT_EQ(got.steps, want.steps);
  EXPECT_EQ(got.reason, want.reason);
  EXPECT_DOUBLE_EQ(got.duration_s, want.duration_s);
  EXPECT_DOUBLE_EQ(got.energy_j, want.energy_j);
  EXPECT_DOUBLE_EQ(got.score, want.score);
}

// The episode as it should be scored: the states given directly.
void score(GraphEpisode* want, const FishState& s) {
  if (!want->started()) want->begin(s);
  else if (!want->done()) want->add(s);
}

struct Recorded {
  std::vector<std::string> skipped, refused;
  std::atomic<int> asked{0}, came{0};
};

GraphEpisodeFeed::Hooks recordingHooks(Recorded* r) {
  GraphEpisodeFeed::Hooks h;
  h.skipped = [r](const std::string& why) { r->skipped.push_back(why); };
  h.refused = [r](const std::string& why) { r->refused.push_back(why); };
  h.askOperator = [r] { ++r->asked; };
  h.operatorCame = [r] { ++r->came; };
  return h;
}

GraphEpisodeFeed::Config realFish() {
  GraphEpisodeFeed::Config c;
  c.real_fish = true;
  c.measured_energy = false;
  c.start_tolerance = 0.1;
  c.tracker_timeout = 0.1;
  return c;
}

// Runs one real-fish episode in a thread, as the trainer node's worker does.
struct RealFishEpisode {
  GraphEpisodeFeed& feed;
  GraphEpisode episode;
  std::string error;
  std::thread worker;
  explicit RealFishEpisode(GraphEpisodeFeed& f, GraphEpisode::Energy energy = GraphEpisode::Energy::kFromEfforts)
      : feed(f), episode(tenTickTask(), energy) {
    feed.begin();
    worker = std::thread([this] {
      try {
        for (;;) {  // as the trainer: a refused start is started over, the operator asked again
          try {
            feed.waitForOperator();
            feed.run(&episode, tenTickTask(), 0, 10.0);
            break;
          } catch (const StartRefused&) {
            feed.begin();
          }
        }
      } catch (const std::exception& e) {
        error = e.what();
      }
    });
  }
  void expectScoredAs(const GraphEpisode& want) {
    ASSERT_TRUE(eventually([&] { return episode.done(); }));
    worker.join();
    EXPECT_EQ(error, "");
    expectSameMetrics(episode.metrics(), want.metrics());
  }
  // The operator says the fish is at the start; returns once the episode takes ticks.
  void operatorReady() {
    ASSERT_TRUE(eventually([&] { return feed.waitingForOperator(); }));
    EXPECT_TRUE(feed.operatorReady());
    ASSERT_TRUE(eventually([&] { return !feed.waitingForOperator(); }));
  }
  ~RealFishEpisode() {
    if (worker.joinable()) worker.join();
  }
};

}  // namespace

TEST(GraphEpisodeFeed, SecondsBetweenStampsAreRosDurations) {
  EXPECT_EQ(secondsBetween(1500000000, 0), 1.0 + 1e-9 * 500000000.0);
  EXPECT_EQ(secondsBetween(0, 300000000), -1.0 + 1e-9 * 700000000.0) << "whole seconds down, the rest in [0, 1 s)";
  EXPECT_EQ(secondsBetween(kResetNs + 3 * kTickNs, kResetNs), 1e-9 * 60000000.0);
}

TEST(GraphEpisodeFeed, InSimulationPairsTheTopicsByStampAndTimesTheEpisodeFromTheReset) {
  std::atomic<bool> stop{false};
  Recorded rec;
  GraphEpisodeFeed feed(GraphEpisodeFeed::Config{}, recordingHooks(&rec), stop);
  GraphEpisode episode(tenTickTask(), GraphEpisode::Energy::kMeasured);
  GraphEpisode want(tenTickTask(), GraphEpisode::Energy::kMeasured);

  feed.addOdom(kResetNs - 2 * kTickNs, odomAt(0.0));  // before begin(): not an episode's
  feed.addJoints(kResetNs - 2 * kTickNs, jointsMoving(1.0));
  feed.addEnergy(kResetNs - 2 * kTickNs, 1.0);
  feed.begin();
  // A state from before the reset (the simulator's last of the previous episode) must not start it.
  feed.addOdom(kResetNs - kTickNs, odomAt(3.0));
  feed.addJoints(kResetNs - kTickNs, jointsMoving(1.0));
  feed.addEnergy(kResetNs - kTickNs, 100.0);
  for (int k = 0; k <= 12; ++k) {
    const std::int64_t stamp = kResetNs + k * kTickNs;
    const double x = 0.01 * k, energy = 7.0 + 0.5 * k;
    // The topics in another order than they are paired in; tick 4 lost its odometry.
    if (k != 4) feed.addOdom(stamp, odomAt(x));
    feed.addEnergy(stamp, energy);
    feed.addJoints(stamp, jointsMoving(2.0));
    if (k == 4) continue;
    score(&want, expected(x, 2.0, secondsBetween(stamp, kResetNs), energy));
  }
  feed.run(&episode, tenTickTask(), kResetNs, 10.0);
  ASSERT_TRUE(episode.done());
  ASSERT_TRUE(want.done());
  expectSameMetrics(episode.metrics(), want.metrics());
  EXPECT_FALSE(feed.collecting());
  EXPECT_EQ(feed.skippedTicks(), 1);
  ASSERT_EQ(rec.skipped.size(), 1u);
  EXPECT_EQ(rec.skipped[0], "the tick at 5.080 s came without fish/odom : skipped");
  EXPECT_EQ(rec.asked, 0) << "no operator in simulation";
}

TEST(GraphEpisodeFeed, InSimulationAnEpisodeWhoseFirstStateWasLostIsNotScoredFromALaterTick) {
  // A subscription that connected after the simulator published the reset's state: the first whole
  // tick is one period late. Scored from there, the episode would be another than in process.
  for (const bool odom_lost : {true, false}) {
    std::atomic<bool> stop{false};
    Recorded rec;
    GraphEpisodeFeed feed(GraphEpisodeFeed::Config{}, recordingHooks(&rec), stop);
    GraphEpisode episode(tenTickTask(), GraphEpisode::Energy::kMeasured);
    feed.begin();
    for (int k = odom_lost ? 0 : 1; k <= 12; ++k) {
      const std::int64_t stamp = kResetNs + k * kTickNs;
      if (k > 0 || !odom_lost) feed.addOdom(stamp, odomAt(0.01 * k));
      feed.addJoints(stamp, jointsMoving(2.0));
      feed.addEnergy(stamp, 1.0);
    }
    try {
      feed.run(&episode, tenTickTask(), kResetNs, 10.0);
      FAIL() << "the first state never came whole";
    } catch (const MissedEpisodeStart& e) {
      EXPECT_STREQ(e.what(), "the episode's first state (5.000 s) never came whole; the first was at 5.020 s");
    }
    EXPECT_FALSE(episode.started());
    EXPECT_FALSE(feed.collecting());
  }
  // The same ticks with the first one whole start the episode (the case above is the only refusal).
  std::atomic<bool> stop{false};
  Recorded rec;
  GraphEpisodeFeed feed(GraphEpisodeFeed::Config{}, recordingHooks(&rec), stop);
  GraphEpisode episode(tenTickTask(), GraphEpisode::Energy::kMeasured);
  feed.begin();
  for (int k = 0; k <= 12; ++k) {
    feed.addOdom(kResetNs + k * kTickNs, odomAt(0.01 * k));
    feed.addJoints(kResetNs + k * kTickNs, jointsMoving(2.0));
    feed.addEnergy(kResetNs + k * kTickNs, 1.0);
  }
  feed.run(&episode, tenTickTask(), kResetNs, 10.0);
  EXPECT_TRUE(episode.done());
}

TEST(GraphEpisodeFeed, InSimulationATickWithoutItsEnergyNamesTheMissingTopic) {
  std::atomic<bool> stop{false};
  Recorded rec;
  GraphEpisodeFeed::Config c;
  c.pair_window = 2;  // the energy never comes: the third waiting tick pushes the oldest out
  GraphEpisodeFeed feed(c, recordingHooks(&rec), stop);
  feed.begin();
  for (int k = 0; k < 3; ++k) {
    feed.addOdom(k * kTickNs, odomAt(0.0));
    feed.addJoints(k * kTickNs, jointsMoving(1.0));
  }
  EXPECT_EQ(feed.skippedTicks(), 1);
  ASSERT_EQ(rec.skipped.size(), 1u);
  EXPECT_NE(rec.skipped[0].find("fish/energy (no simulator? set energy_source:=efforts)"), std::string::npos)
      << rec.skipped[0];
}

TEST(GraphEpisodeFeed, OnARealFishAStaleTrackerPoseSkipsTheTick) {
  std::atomic<bool> stop{false};
  Recorded rec;
  GraphEpisodeFeed feed(realFish(), recordingHooks(&rec), stop);
  GraphEpisode want(tenTickTask(), GraphEpisode::Energy::kFromEfforts);
  std::int64_t start = 0;
  {
    RealFishEpisode ep(feed);
    ep.operatorReady();
    EXPECT_EQ(rec.asked, 1);
    EXPECT_EQ(rec.came, 1);
    // The tracker reports at its own stamps, 7 ms off the driver's; it stalls around tick 3.
    for (int k = 0; k <= 14; ++k) {
      const std::int64_t stamp = 100 * kTickNs + k * kTickNs;
      const bool tracked = k < 3 || k > 9;
      if (tracked) feed.addOdom(stamp - 7000000, odomAt(0.01 * k));
      feed.addJoints(stamp, jointsMoving(1.0));
      if (!tracked && k > 6) continue;  // more than 0.1 s after the last pose (k = 2, 7 ms early)
      const double x = 0.01 * (tracked ? k : 2);
      if (k == 0) start = stamp;
      score(&want, expected(x, 1.0, secondsBetween(stamp, start), 0.0));
    }
    ep.expectScoredAs(want);
    EXPECT_GT(ep.episode.metrics().energy_j, 0.0) << "the energy from the joint states' efforts";
  }
  EXPECT_EQ(feed.skippedTicks(), 3);
  ASSERT_EQ(rec.skipped.size(), 3u);
  EXPECT_EQ(rec.skipped[0], "no fish/odom within 0.10 s of the joint states at 2.140 s: tick skipped");
  EXPECT_EQ(feed.refusedStarts(), 0);
}

TEST(GraphEpisodeFeed, OnARealFishAStartFarFromTheTasksIsNotScoredAndTheOperatorIsAskedAgain) {
  std::atomic<bool> stop{false};
  Recorded rec;
  GraphEpisodeFeed feed(realFish(), recordingHooks(&rec), stop);
  GraphEpisode want(tenTickTask(), GraphEpisode::Energy::kFromEfforts);
  {
    RealFishEpisode ep(feed);
    ep.operatorReady();
    // The operator forgot to put the fish back: it is 0.5 m from the start (tolerance 0.1 m).
    feed.addOdom(0, odomAt(0.5));
    feed.addJoints(0, jointsMoving(1.0));
    ASSERT_TRUE(eventually([&] { return rec.asked == 2; })) << "asked again";
    EXPECT_EQ(feed.refusedStarts(), 1);
    ASSERT_EQ(rec.refused.size(), 1u);
    EXPECT_EQ(rec.refused[0],
              "episode not scored: the fish starts at (0.50, 0.00), 0.50 m from the task's start (start_tolerance 0.10 m)");
    EXPECT_FALSE(ep.episode.started());
    ep.operatorReady();
    for (int k = 0; k <= 12; ++k) {
      const std::int64_t stamp = 50 * kTickNs + k * kTickNs;
      feed.addOdom(stamp, odomAt(0.05 + 0.01 * k));  // within the tolerance
      feed.addJoints(stamp, jointsMoving(1.0));
      score(&want, expected(0.05 + 0.01 * k, 1.0, secondsBetween(stamp, 50 * kTickNs), 0.0));
    }
    ep.expectScoredAs(want);
  }
  EXPECT_EQ(rec.came, 2);
  EXPECT_EQ(feed.skippedTicks(), 0);
}

// The trainer restarts the CPG once the fish is at the start, then drops what came in before: the
// episode starts at the first state of the restarted CPG, not at one of the old oscillator state.
TEST(GraphEpisodeFeed, OnARealFishTheEpisodeStartsAtTheFirstStateAfterTheTicksSoFarAreDropped) {
  std::atomic<bool> stop{false};
  Recorded rec;
  GraphEpisodeFeed feed(realFish(), recordingHooks(&rec), stop);
  GraphEpisode want(tenTickTask(), GraphEpisode::Energy::kFromEfforts);
  GraphEpisode episode(tenTickTask(), GraphEpisode::Energy::kFromEfforts);
  feed.begin();
  feed.startNow();
  for (int k = 0; k < 3; ++k) {  // would be refused as a start: 0.5 m from it
    feed.addOdom(k * kTickNs, odomAt(0.5));
    feed.addJoints(k * kTickNs, jointsMoving(1.0));
  }
  feed.dropTicksSoFar();
  for (int k = 3; k <= 15; ++k) {
    feed.addOdom(k * kTickNs, odomAt(0.01 * k));
    feed.addJoints(k * kTickNs, jointsMoving(1.0));
    score(&want, expected(0.01 * k, 1.0, secondsBetween(k * kTickNs, 3 * kTickNs), 0.0));
  }
  feed.run(&episode, tenTickTask(), 0, 10.0);
  ASSERT_TRUE(episode.done());
  expectSameMetrics(episode.metrics(), want.metrics());
  EXPECT_EQ(feed.refusedStarts(), 0);

  // Not dropped, the same first states are refused: the caller starts the episode over.
  GraphEpisode again(tenTickTask(), GraphEpisode::Energy::kFromEfforts);
  feed.begin();
  feed.startNow();
  feed.addOdom(20 * kTickNs, odomAt(0.5));
  feed.addJoints(20 * kTickNs, jointsMoving(1.0));
  EXPECT_THROW(feed.run(&again, tenTickTask(), 0, 10.0), StartRefused);
  EXPECT_EQ(feed.refusedStarts(), 1);
  EXPECT_FALSE(again.started());
}

TEST(GraphEpisodeFeed, TheOperatorIsReadyOnlyWhenAnEpisodeWaits) {
  std::atomic<bool> stop{false};
  Recorded rec;
  GraphEpisodeFeed sim(GraphEpisodeFeed::Config{}, recordingHooks(&rec), stop);
  sim.begin();
  EXPECT_FALSE(sim.operatorReady()) << "~next_episode when nothing waits";
  EXPECT_FALSE(sim.startWhileRunning()) << "~start in simulation does not start an episode";
  GraphEpisodeFeed fish(realFish(), recordingHooks(&rec), stop);
  EXPECT_FALSE(fish.operatorReady());
  EXPECT_FALSE(fish.startWhileRunning()) << "no episode collecting";
  fish.begin();
  EXPECT_TRUE(fish.startWhileRunning()) << "~start during a real-fish episode: the operator is ready";
}

TEST(GraphEpisodeFeed, AStopEndsTheWaitForTheOperator) {
  std::atomic<bool> stop{false};
  Recorded rec;
  GraphEpisodeFeed feed(realFish(), recordingHooks(&rec), stop);
  RealFishEpisode ep(feed);
  ASSERT_TRUE(eventually([&] { return feed.waitingForOperator(); }));
  stop = true;
  feed.wake();
  ep.worker.join();
  EXPECT_EQ(ep.error, "stopped while waiting for the operator");
  EXPECT_FALSE(ep.episode.started());
  EXPECT_FALSE(feed.collecting());
}

TEST(GraphEpisodeFeed, AFeedWithoutTicksTimesOut) {
  std::atomic<bool> stop{false};
  Recorded rec;
  GraphEpisodeFeed feed(GraphEpisodeFeed::Config{}, recordingHooks(&rec), stop);
  GraphEpisode episode(tenTickTask(), GraphEpisode::Energy::kMeasured);
  feed.begin();
  try {
    feed.run(&episode, tenTickTask(), kResetNs, 0.05);
    FAIL() << "no tick came";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("episode timed out after 0.050000 s (wall) at t = 0.000000 s"), std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(feed.collecting());
}

TEST(GraphEpisodeFeed, ShuttingDownEndsTheEpisodeUnfinished) {
  std::atomic<bool> stop{false};
  GraphEpisodeFeed::Hooks hooks;
  hooks.ok = [] { return false; };
  GraphEpisodeFeed feed(GraphEpisodeFeed::Config{}, hooks, stop);
  GraphEpisode episode(tenTickTask(), GraphEpisode::Energy::kMeasured);
  feed.begin();
  feed.run(&episode, tenTickTask(), kResetNs, 10.0);
  EXPECT_FALSE(episode.done());
}

namespace {

// A 6 V rail whose current ramps 1 A + 10 A/s from the reset: power 6 + 60 t W.
constexpr double kRail = 6.0;
double rampCurrent(std::int64_t stamp) { return 1.0 + 10.0 * secondsBetween(stamp, kResetNs); }
double rampEnergy(double t) { return 6.0 * t + 30.0 * t * t; }  // its integral from the reset

GraphEpisodeFeed::Config metered() {
  GraphEpisodeFeed::Config c;
  c.measured_energy = false;
  c.metered = true;
  c.power_timeout = 0.05;
  return c;
}

// Sim ticks 0..12 from the reset (odometry and joints), the meter at 100 Hz until `meter_until`
// (ns after the reset); with `late_meter` each tick's samples come after the tick's messages.
void feedMeteredTicks(GraphEpisodeFeed* feed, std::int64_t meter_until, bool late_meter) {
  constexpr std::int64_t kSampleNs = kTickNs / 2;
  std::int64_t next_sample = kResetNs - 2 * kSampleNs;
  for (int k = 0; k <= 12; ++k) {
    const std::int64_t stamp = kResetNs + k * kTickNs;
    auto meter = [&] {
      for (; next_sample <= stamp && next_sample <= kResetNs + meter_until; next_sample += kSampleNs) {
        feed->addPower(next_sample, kRail, rampCurrent(next_sample));
      }
    };
    if (!late_meter) meter();
    feed->addOdom(stamp, odomAt(0.01 * k));
    feed->addJoints(stamp, jointsMoving(0.0));  // efforts of 0: only the meter has the energy
    if (late_meter) meter();
  }
}

}  // namespace

TEST(GraphEpisodeFeed, MeteredEnergyIsTheRailsIntegralOverEachTickFromTheStamps) {
  for (bool late_meter : {false, true}) {
    std::atomic<bool> stop{false};
    Recorded rec;
    GraphEpisodeFeed feed(metered(), recordingHooks(&rec), stop);
    GraphEpisode episode(tenTickTask(), GraphEpisode::Energy::kMeasured);
    GraphEpisode want(tenTickTask(), GraphEpisode::Energy::kMeasured);
    feed.begin();
    feedMeteredTicks(&feed, 12 * kTickNs, late_meter);
    for (int k = 0; k <= 12; ++k) {
      const double t = secondsBetween(kResetNs + k * kTickNs, kResetNs);
      score(&want, expected(0.01 * k, 0.0, t, rampEnergy(t)));
    }
    feed.run(&episode, tenTickTask(), kResetNs, 10.0);
    ASSERT_TRUE(episode.done());
    EXPECT_NEAR(episode.metrics().energy_j, want.metrics().energy_j, 1e-9) << "late meter " << late_meter;
    EXPECT_NEAR(episode.metrics().energy_j, rampEnergy(0.2), 1e-9);
    EXPECT_NEAR(episode.metrics().score, want.metrics().score, 1e-9);
    EXPECT_TRUE(rec.skipped.empty());
  }
}

TEST(GraphEpisodeFeed, AMeterThatStopsEndsTheEpisodeUnscoredNamingIt) {
  std::atomic<bool> stop{false};
  Recorded rec;
  GraphEpisodeFeed feed(metered(), recordingHooks(&rec), stop);
  GraphEpisode episode(tenTickTask(), GraphEpisode::Energy::kMeasured);
  feed.begin();
  feedMeteredTicks(&feed, 3 * kTickNs, false);  // the meter stops at 60 ms, the timeout is 50 ms
  try {
    feed.run(&episode, tenTickTask(), kResetNs, 10.0);
    FAIL() << "scored with a stopped meter";
  } catch (const EpisodeNotScored& e) {
    const std::string why = e.what();
    EXPECT_NE(why.find("episode not scored"), std::string::npos) << why;
    EXPECT_NE(why.find("fish/power_meter"), std::string::npos) << why;
    EXPECT_NE(why.find("stale"), std::string::npos) << why;
  }
  EXPECT_FALSE(episode.done());
  EXPECT_FALSE(feed.collecting());
}

TEST(GraphEpisodeFeed, AMeterSampleWithNanOrNegativeVoltageIsRefusedAndItsEpisodeNotScored) {
  for (double bad_voltage : {std::nan(""), -6.0}) {
    std::atomic<bool> stop{false};
    Recorded rec;
    GraphEpisodeFeed feed(metered(), recordingHooks(&rec), stop);
    GraphEpisode episode(tenTickTask(), GraphEpisode::Energy::kMeasured);
    feed.begin();
    EXPECT_NE(feed.addPower(kResetNs + 3 * kTickNs + 5000000, bad_voltage, 1.0), "");
    feedMeteredTicks(&feed, 12 * kTickNs, false);
    try {
      feed.run(&episode, tenTickTask(), kResetNs, 10.0);
      FAIL() << "scored over a refused sample";
    } catch (const EpisodeNotScored& e) {
      EXPECT_NE(std::string(e.what()).find("voltage"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(episode.done());
  }
}

TEST(GraphEpisodeFeed, OnARealFishTheMeteredEnergyIsTheRailsFromTheOperatorsStart) {
  // The driver's ticks with the tracker's poses (3 ms off), the meter at 100 Hz on its own stamps
  // (4 ms off the ticks): the episode's energy is the rail's from its first tick to its last.
  std::atomic<bool> stop{false};
  Recorded rec;
  GraphEpisodeFeed::Config c = realFish();
  c.metered = true;
  c.power_timeout = 0.05;
  GraphEpisodeFeed feed(c, recordingHooks(&rec), stop);
  RealFishEpisode ep(feed, GraphEpisode::Energy::kMeasured);
  ep.operatorReady();
  const std::int64_t first = kResetNs;  // the first tick after the operator came
  for (std::int64_t s = first - 4 * kTickNs + 4000000; s < first + 14 * kTickNs; s += kTickNs / 2) {
    feed.addPower(s, kRail, rampCurrent(s));
    if ((s - first - 4000000) % kTickNs == 0 && s - 4000000 >= first) {
      const std::int64_t tick = s - 4000000;
      feed.addOdom(tick - 3000000, odomAt(0.01 * static_cast<double>((tick - first) / kTickNs)));
      feed.addJoints(tick, jointsMoving(0.0));
    }
  }
  ASSERT_TRUE(eventually([&] { return ep.episode.done(); }));
  ep.worker.join();
  EXPECT_EQ(ep.error, "");
  const double t_end = 0.02 * ep.episode.ticks();
  // The ramp's power is linear, so the samples' trapezoids are exact.
  EXPECT_NEAR(ep.episode.metrics().energy_j, rampEnergy(t_end) - rampEnergy(0.0), 1e-9);
  EXPECT_TRUE(rec.skipped.empty());
}

TEST(GraphEpisodeFeed, OnARealFishWithoutEffortsTheEpisodesEnergyIsExactlyZeroAndAProblem) {
  // The Maestro reports positions only: efforts of 0, so energy_source efforts integrates 0 J.
  std::atomic<bool> stop{false};
  Recorded rec;
  GraphEpisodeFeed feed(realFish(), recordingHooks(&rec), stop);
  RealFishEpisode ep(feed);
  ep.operatorReady();
  for (int k = 0; k <= 12; ++k) {
    const std::int64_t stamp = 100 * kTickNs + k * kTickNs;
    feed.addOdom(stamp, odomAt(0.01 * k));
    feed.addJoints(stamp, jointsMoving(0.0));
  }
  ASSERT_TRUE(eventually([&] { return ep.episode.done(); }));
  ep.worker.join();
  EXPECT_EQ(ep.episode.metrics().energy_j, 0.0);
  const std::string why = zeroEnergyProblem(ep.episode.metrics().energy_j, ep.episode.ticks(), "efforts");
  EXPECT_NE(why.find("energy_source efforts"), std::string::npos) << why;
}

TEST(GraphEpisodeFeed, AnEpisodeOfExactlyZeroEnergyIsAProblemNamingTheEnergySource) {
  const std::string efforts = zeroEnergyProblem(0.0, 500, "efforts");
  EXPECT_NE(efforts.find("energy_source efforts"), std::string::npos) << efforts;
  EXPECT_NE(efforts.find("energy_source:=power"), std::string::npos) << efforts;
  EXPECT_NE(zeroEnergyProblem(0.0, 500, "power").find("energy_source power"), std::string::npos);
  EXPECT_EQ(zeroEnergyProblem(1e-9, 500, "efforts"), "");
  EXPECT_EQ(zeroEnergyProblem(0.0, 1, "efforts"), "") << "an episode over at its first tick has spent nothing";
}

// The swim back between episodes reads the newest tracked pose, meters its own energy, and starts
// the episode itself (no operator).
TEST(GraphEpisodeFeed, OnARealFishTheNewestTrackedPoseAndTheLegsEnergyAreKeptBetweenEpisodes) {
  Recorded rec;
  std::atomic<bool> stop{false};
  GraphEpisodeFeed::Config c = realFish();
  c.metered = true;
  GraphEpisodeFeed feed(c, recordingHooks(&rec), stop);
  EXPECT_FALSE(feed.newestTracked());
  feed.addOdom(kResetNs, odomAt(0.3));
  feed.addOdom(kResetNs + kTickNs, odomAt(0.4));
  ASSERT_TRUE(feed.newestTracked());
  EXPECT_EQ(feed.newestTracked()->first, kResetNs + kTickNs);
  EXPECT_DOUBLE_EQ(feed.newestTracked()->second.pose.x, 0.4);
  // 6 V x 2 A for 1 s, then a refused sample (NaN) that adds nothing; off: nothing more.
  feed.meterLeg(true);
  feed.addPower(kResetNs, 6.0, 2.0);
  feed.addPower(kResetNs + 1000000000, 6.0, 2.0);
  EXPECT_NE(feed.addPower(kResetNs + 1010000000, std::nan(""), 2.0), "");
  EXPECT_NEAR(feed.legEnergy(), 12.0, 1e-9);
  feed.meterLeg(false);
  feed.addPower(kResetNs + 2000000000, 6.0, 2.0);
  EXPECT_NEAR(feed.legEnergy(), 12.0, 1e-9);
  feed.meterLeg(true);
  EXPECT_EQ(feed.legEnergy(), 0.0);
}

TEST(GraphEpisodeFeed, OnARealFishAnEpisodeStartedWithoutTheOperatorDropsTheStatesOfTheReturn) {
  Recorded rec;
  std::atomic<bool> stop{false};
  GraphEpisodeFeed feed(realFish(), recordingHooks(&rec), stop);
  GraphEpisode got(tenTickTask(), GraphEpisode::Energy::kFromEfforts), want(tenTickTask(), GraphEpisode::Energy::kFromEfforts);
  feed.begin();
  // The return leg's ticks, far from the start: dropped when the episode starts.
  for (int k = 0; k < 5; ++k) {
    feed.addOdom(k * kTickNs, odomAt(2.0));
    feed.addJoints(k * kTickNs, jointsMoving(1.0));
  }
  feed.startNow();
  EXPECT_EQ(rec.came, 1);
  EXPECT_EQ(rec.asked, 0);
  std::thread worker([&] { feed.run(&got, tenTickTask(), 0, 10.0); });
  for (int k = 5; k < 20; ++k) {
    const std::int64_t stamp = k * kTickNs;
    feed.addOdom(stamp, odomAt(0.01 * (k - 5)));
    feed.addJoints(stamp, jointsMoving(1.0));
    score(&want, expected(0.01 * (k - 5), 1.0, (k - 5) * 0.02, 0.0));
  }
  ASSERT_TRUE(eventually([&] { return got.done(); }));
  worker.join();
  EXPECT_TRUE(rec.refused.empty());
  expectSameMetrics(got.metrics(), want.metrics());
}

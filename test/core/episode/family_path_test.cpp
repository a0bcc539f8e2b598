// The controller family on paths: a family path run switches to the next waypoint and follows its
// bearing; the family's random paths are seeded, valid and within their distribution; bad options
// are refused naming them.
#include "asc_fish/core/episode/family_path.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <set>
#include <utility>

namespace asc_fish {
namespace {

const std::string kConfig = std::string(ASC_FISH_SOURCE_DIR) + "/config/";

CpgParams straightGait() { return loadCpgParams(kConfig + "cpg_hand_gait.yaml"); }

// Straight, and alone from 0.5 rad a left turn: the hand gait slower with its offsets at -0.1 rad.
BearingFamily family() {
  BearingFamily f;
  f.sets = {{0.0, straightGait()}, {0.5, straightGait()}};
  f.sets[1].params.offset.setConstant(-0.1);
  f.sets[1].params.frequency.setConstant(1.3);
  return f;
}

TaskSpec path(std::vector<Eigen::Vector2d> waypoints) {
  TaskSpec t = loadTaskSpec(kConfig + "task1.yaml");
  t.name = "family_path";
  t.targets = std::move(waypoints);
  t.reach_radius = 0.2;
  t.time_limit = 30.0;
  return t;
}

class FamilyPathTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { sim_ = new FishSim(defaultModelPath()); }
  static void TearDownTestSuite() { delete sim_; }
  static FishSim* sim_;
};
FishSim* FamilyPathTest::sim_ = nullptr;

// After waypoint 0 the family follows the bearing to waypoint 1, to the left or (mirrored) to the
// right; the straight gait alone reaches waypoint 0 and misses either.
TEST_F(FamilyPathTest, SwitchesToTheNextWaypointAndFollowsItsBearing) {
  const BearingFamily f = family();
  for (const double side : {1.0, -1.0}) {
    const TaskSpec p = path({{1.0, 0.0}, {1.6, side * 1.0}});
    const PathRunResult r = runFamilyPath(*sim_, f, p, true);
    ASSERT_EQ(r.segments.size(), 2u) << "side " << side;
    EXPECT_EQ(r.segments[0].reason, DoneReason::kReachedTarget);
    EXPECT_TRUE(r.success) << "side " << side << ": " << toString(r.segments[1].reason);
    EXPECT_EQ(r.reached, 2);
    const Pose2D& end = r.trajectory.back().state.pose;
    EXPECT_GT(side * end.y, 0.7) << "it turned towards waypoint 1";
    const PathRunResult fixed = runPath(*sim_, p, {{straightGait(), nullptr}, {straightGait(), nullptr}}, false);
    EXPECT_EQ(fixed.segments.at(0).reason, DoneReason::kReachedTarget);
    EXPECT_FALSE(fixed.success) << "side " << side;
  }
}

// A family of one set is its gait: the run equals runPath with that gait fixed, to the bit.
TEST_F(FamilyPathTest, OneSetFamilyIsTheFixedGait) {
  BearingFamily one;
  one.sets = {{0.0, straightGait()}};
  const TaskSpec p = path({{1.0, 0.0}, {2.0, 0.1}});
  const PathRunResult a = runFamilyPath(*sim_, one, p, false);
  const PathRunResult b = runPath(*sim_, p, {{straightGait(), nullptr}, {straightGait(), nullptr}}, false);
  ASSERT_EQ(a.segments.size(), b.segments.size());
  EXPECT_EQ(a.energy_j, b.energy_j);
  EXPECT_EQ(a.reached, b.reached);
}

// With retries a missed waypoint is swum for again from where its finish line was crossed, and only
// then does the path hand over; without, it hands over at once (the graph's rule).
TEST_F(FamilyPathTest, AMissedWaypointIsRetriedWhenAsked) {
  const TaskSpec p = path({{1.0, 0.0}, {1.6, 1.0}});
  const std::vector<SegmentPolicy> fixed(2, SegmentPolicy(straightGait(), nullptr));
  const PathRunResult strict = runPath(*sim_, p, fixed, false);
  ASSERT_EQ(strict.segments.size(), 2u);
  ASSERT_EQ(strict.segments[1].reason, DoneReason::kPassedTarget);
  EXPECT_EQ(strict.retries, 0);
  const PathRunResult again = runPath(*sim_, p, fixed, true, ServoMuxConfig{}, 2);
  // The straight gait swims on away from waypoint 1: the retry ends at the time limit, the path with it.
  ASSERT_EQ(again.segment_waypoint, (std::vector<int>{0, 1, 1}));
  EXPECT_EQ(again.retries, 1);
  EXPECT_EQ(again.segments[1].reason, DoneReason::kPassedTarget);
  EXPECT_EQ(again.segments[2].reason, DoneReason::kTimeLimit);
  EXPECT_EQ(again.segments[1].energy_j, strict.segments[1].energy_j);  // the same swim up to the miss
  EXPECT_GT(again.duration_s, strict.duration_s);
  EXPECT_FALSE(again.success);
  EXPECT_EQ(again.reached, 1);
  EXPECT_THROW(runPath(*sim_, p, fixed, false, ServoMuxConfig{}, -1), std::invalid_argument);
}

// The graph's follower (fish_goal) fed with the nose of a runPath trajectory, one position a tick:
// it hands over or retries on the ticks where runPath's segments ended, holds the waypoint each
// segment swam for, and counts what runPath counts.
void expectFollowerAgrees(const TaskSpec& p, const PathRunResult& r, int retries) {
  ASSERT_FALSE(r.trajectory.empty());
  WaypointFollower f(Eigen::Vector2d(p.start.x, p.start.y), p.targets, p.reach_radius, retries);
  using Event = std::pair<std::size_t, WaypointEvent>;
  std::vector<Event> expected, seen;
  std::vector<std::size_t> end_row;  // trajectory row of each segment's last tick (row 0: the start)
  std::size_t row = 0;
  for (std::size_t j = 0; j < r.segments.size(); ++j) {
    row += static_cast<std::size_t>(r.segments[j].steps);
    end_row.push_back(row);
    const DoneReason why = r.segments[j].reason;
    const bool again = j + 1 < r.segments.size() && r.segment_waypoint[j + 1] == r.segment_waypoint[j];
    if (why == DoneReason::kReachedTarget) expected.emplace_back(row, WaypointEvent::kReached);
    if (why == DoneReason::kPassedTarget) expected.emplace_back(row, again ? WaypointEvent::kRetry : WaypointEvent::kMissed);
  }
  ASSERT_EQ(row + 1, r.trajectory.size());
  std::size_t segment = 0;
  for (std::size_t k = 1; k < r.trajectory.size(); ++k) {
    while (segment + 1 < end_row.size() && k > end_row[segment]) ++segment;
    ASSERT_EQ(f.index(), r.segment_waypoint[segment]) << "row " << k;
    const Eigen::Vector2d nose(r.trajectory[k].state.pose.x, r.trajectory[k].state.pose.y);
    for (WaypointEvent e; (e = f.update(nose)) != WaypointEvent::kNone;) seen.emplace_back(k, e);
  }
  EXPECT_EQ(seen, expected);
  EXPECT_EQ(f.reached(), r.reached);
  EXPECT_EQ(f.totalRetries(), r.retries);
}

TEST_F(FamilyPathTest, TheGraphsFollowerSwitchesWhereRunPathDoes) {
  const std::vector<SegmentPolicy> fixed(2, SegmentPolicy(straightGait(), nullptr));
  // The straight gait misses waypoint 1 to its left, and every retry of it (time limit).
  const TaskSpec beside = path({{1.0, 0.0}, {1.6, 1.0}});
  // The family after a turn of 150 deg: it comes in beside waypoint 1 and reaches it on the retry.
  TaskSpec back = path({{1.0, 0.0}, {-0.39, 0.8}});
  back.reach_radius = 0.1;
  // After a turn of about 115 deg and another one back: misses, retries and hand-overs.
  const TaskSpec sharp = path({{1.0, 0.0}, {0.6, 0.8}, {-0.6, 0.6}});
  int retried = 0;
  for (const int retries : {0, 1, 2}) {
    SCOPED_TRACE("retries " + std::to_string(retries));
    const PathRunResult a = runPath(*sim_, beside, fixed, true, ServoMuxConfig{}, retries);
    expectFollowerAgrees(beside, a, retries);
    const PathRunResult b = runFamilyPath(*sim_, family(), back, true, retries);
    expectFollowerAgrees(back, b, retries);
    EXPECT_EQ(b.success, retries > 0);
    const PathRunResult c = runFamilyPath(*sim_, family(), sharp, true, retries);
    expectFollowerAgrees(sharp, c, retries);
    retried += a.retries + b.retries + c.retries;
  }
  EXPECT_GE(retried, 6);
}

TEST_F(FamilyPathTest, BadPathsAndFamiliesAreRefused) {
  EXPECT_THROW(runFamilyPath(*sim_, family(), path({}), false), TaskError);
  EXPECT_THROW(runFamilyPath(*sim_, family(), path({{1.0, 0.0}, {1.05, 0.0}}), false), TaskError);
  EXPECT_THROW(runFamilyPath(*sim_, BearingFamily{}, path({{1.0, 0.0}}), false), std::invalid_argument);
}

TEST(FamilyRandomPaths, SeededValidAndTurningAnywhere) {
  const RandomPathOptions o = familyRandomPathOptions();
  std::set<std::size_t> counts;
  int sharp_left = 0, sharp_right = 0;
  for (int k = 0; k < 100; ++k) {
    const TaskSpec t = randomPath(o, 3, k);
    EXPECT_NO_THROW(validatePath(t));
    EXPECT_EQ(t.reach_radius, 0.1);
    EXPECT_EQ(t.time_limit, 60.0);
    counts.insert(t.targets.size());
    Eigen::Vector2d prev(0, 0), dir(1, 0);
    for (const Eigen::Vector2d& w : t.targets) {
      const double leg = (w - prev).norm();
      EXPECT_GE(leg, 1.5 - 1e-12);
      EXPECT_LE(leg, 4.0 + 1e-12);
      const Eigen::Vector2d d = (w - prev) / leg;
      // A turn beyond 90 deg (the first one from the start heading +x) either way.
      if (dir.dot(d) < 0.0) (dir.x() * d.y() - dir.y() * d.x() > 0 ? sharp_left : sharp_right)++;
      dir = d;
      prev = w;
    }
    EXPECT_EQ(randomPath(o, 3, k).targets, t.targets);
    EXPECT_NE(randomPath(o, 4, k).targets, t.targets);
  }
  EXPECT_EQ(counts, (std::set<std::size_t>{3, 4, 5}));
  EXPECT_GT(sharp_left, 30);
  EXPECT_GT(sharp_right, 30);
}

TEST(FamilyRandomPaths, BadOptionsAreRefusedNamingThem) {
  const auto refused = [](RandomPathOptions o, const std::string& names) {
    try {
      validateRandomPathOptions(o);
      ADD_FAILURE() << "accepted; expected a message naming " << names;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(names), std::string::npos) << e.what();
    }
    EXPECT_THROW(randomPath(o, 1, 0), std::invalid_argument);
  };
  const RandomPathOptions good = familyRandomPathOptions();
  EXPECT_NO_THROW(validateRandomPathOptions(good));
  const std::vector<std::pair<std::function<void(RandomPathOptions&)>, std::string>> bad = {
      {[](RandomPathOptions& o) { o.waypoints_min = 0; }, "--waypoints"},
      {[](RandomPathOptions& o) { o.waypoints_max = 2; }, "--waypoints"},
      {[](RandomPathOptions& o) { o.leg_min = 0.05; }, "--legs"},  // within the reach radius
      {[](RandomPathOptions& o) { o.leg_max = NAN; }, "--legs"},
      {[](RandomPathOptions& o) { o.max_turn = 4.0; }, "--turn"},
      {[](RandomPathOptions& o) { o.first_bearing = -0.1; }, "--bearing"},
      {[](RandomPathOptions& o) { o.reach_radius = 0.0; }, "--reach"},
      {[](RandomPathOptions& o) { o.time_limit = -1.0; }, "--time-limit"},
  };
  for (const auto& [spoil, name] : bad) {
    RandomPathOptions o = good;
    spoil(o);
    refused(o, name);
  }
}

}  // namespace
}  // namespace asc_fish

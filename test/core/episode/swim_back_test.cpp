// SwimBack: the decisions of a return leg from tracked states (where it steers, when it glides, when
// it is ready, failures and the operator), the task framed from an actual start, and the leg in a
// FishSim with walls chained between two episodes.
#include "asc_fish/core/episode/swim_back.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "asc_fish/core/episode/rollout.h"
#include "asc_fish/core/episode/swim_back_rollout.h"

namespace asc_fish {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

const TankWalls kTank{-1.5, 5.5, -2.0, 4.0};

CpgParams handGait() { return loadCpgParams(std::string(ASC_FISH_SOURCE_DIR) + "/config/cpg_hand_gait.yaml"); }

FishState at(double t, double x, double y, double yaw, double vx = 0.0, double vy = 0.0) {
  FishState s;
  s.time = t;
  s.pose = Pose2D{x, y, yaw};
  s.vx_world = vx;
  s.vy_world = vy;
  return s;
}

// Feeds states moving at (vx, vy) from (x, y) for `seconds` at 50 Hz, until the mode changes or a
// failure is named; returns the last command.
SwimBackCommand feed(SwimBack& sb, double* t, double x, double y, double yaw, double vx, double vy, double seconds) {
  SwimBackCommand c;
  const SwimBackMode mode = sb.mode();
  const double t0 = *t;
  while (*t < t0 + seconds - 1e-9) {
    const double dt = *t - t0;
    c = sb.update(at(*t, x + vx * dt, y + vy * dt, yaw, vx, vy));
    *t += 0.02;
    if (c.mode != mode || c.note.find("failed") != std::string::npos) break;
  }
  return c;
}

TEST(SwimBack, RefusesABadConfigNamingTheFieldAndAStartOutsideTheTank) {
  SwimBackConfig c;
  c.position_tolerance = 0.0;
  EXPECT_THAT([&] { c.validate(); }, ThrowsMessage<std::invalid_argument>(HasSubstr("position_tolerance")));
  c = SwimBackConfig{};
  c.offset_limit = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT([&] { c.validate(); }, ThrowsMessage<std::invalid_argument>(HasSubstr("offset_limit")));
  c = SwimBackConfig{};
  c.max_failures = 0;
  EXPECT_THAT([&] { c.validate(); }, ThrowsMessage<std::invalid_argument>(HasSubstr("max_failures")));
  EXPECT_THAT([&] { SwimBack(SwimBackConfig{}, handGait(), Pose2D{-1.4, 0.0, 0.0}, kTank); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("not inside the tank")));
}

TEST(SwimBack, AFishPastTheTargetTurnsTowardsAPointBehindTheStartInsideTheTank) {
  SwimBack sb(SwimBackConfig{}, handGait(), Pose2D{0.0, 0.0, 0.0}, kTank);
  const SwimBackCommand c = sb.update(at(0.0, 4.0, 0.0, 0.0, 0.19, 0.0));
  EXPECT_EQ(c.mode, SwimBackMode::kSwim);
  EXPECT_TRUE(c.changed);
  EXPECT_LT(c.target.x(), -0.5);  // behind the start, on its line
  EXPECT_NEAR(c.target.y(), 0.0, 1e-9);
  EXPECT_GE(c.target.x(), kTank.x_min + SwimBackConfig{}.wall_margin - 1e-9);
  // The target is straight behind: the turn is saturated, the same offset on every joint.
  const CpgParams g = handGait();
  for (int j = 0; j < kNumJoints; ++j) {
    EXPECT_NEAR(std::abs(c.params.offset(j) - g.offset(j)), SwimBackConfig{}.offset_limit, 1e-12);
    EXPECT_EQ(c.params.amplitude(j), g.amplitude(j));
  }
}

TEST(SwimBack, TurnsLeftWithANegativeOffsetForATargetOnTheLeft) {
  // Behind the start and to its right, heading +x: the start line is ahead on the left.
  SwimBack sb(SwimBackConfig{}, handGait(), Pose2D{0.0, 0.0, 0.0}, TankWalls{-5, 5, -5, 5});
  const SwimBackCommand c = sb.update(at(0.0, -1.2, -1.0, 0.0));
  ASSERT_EQ(c.mode, SwimBackMode::kSwim);
  EXPECT_LT(c.params.offset(0) - handGait().offset(0), 0.0);
}

TEST(SwimBack, GlidesToTheTurningPointTurnsOnTheSpotThenIsReadyAtRest) {
  SwimBackConfig config;
  config.glide_time = 3.0;
  config.exit_travel = 0.6;  // the turning point: 0.6 m behind the start
  SwimBack sb(config, handGait(), Pose2D{0.0, 0.0, 0.0}, kTank);
  double t = 0.0;
  // Swimming along the start line at 0.2 m/s: the glide starts 3 s * 0.2 m/s before the turning point.
  SwimBackCommand c = feed(sb, &t, -1.45, 0.0, -2.5, 0.2, 0.0, 10.0);
  ASSERT_EQ(c.mode, SwimBackMode::kGlide) << c.note;
  EXPECT_THAT(c.note, HasSubstr("gliding"));
  EXPECT_NEAR(-1.45 + 0.2 * (t - 0.02), -1.2, 0.1);
  // At rest there, heading 2.5 rad right of the start's: it turns left on the spot, every offset lowered.
  c = feed(sb, &t, -0.6, 0.0, -2.5, 0.0, 0.0, 3.0);
  ASSERT_EQ(c.mode, SwimBackMode::kSwim) << c.note;
  EXPECT_THAT(c.note, HasSubstr("turning on the spot"));
  for (int j = 0; j < kNumJoints; ++j) {
    EXPECT_NEAR(c.params.offset(j), std::max(handGait().offset(j) - config.turn_offset, -0.27), 1e-12);
    EXPECT_NEAR(c.params.amplitude(j), config.turn_amplitude * handGait().amplitude(j), 1e-12);
  }
  // Turned past the start heading by the (negative) coast: it swims the last stretch closed loop.
  for (const double t0 = t; t < t0 + 3.0 && c.note.find("turned") == std::string::npos; t += 0.02) {
    c = sb.update(at(t, -0.6, 0.0, 0.25));
  }
  ASSERT_EQ(c.mode, SwimBackMode::kSwim) << c.note << " t " << t << " failures " << sb.failures() << " coast " << sb.coastAngle();
  EXPECT_THAT(c.note, HasSubstr("turned"));
  EXPECT_THAT(c.note, HasSubstr("swimming to the start"));
  // Off the line to the left, heading along it: the carrot is on the line ahead, and the fish is
  // steered right (a positive offset turns it clockwise).
  for (const double t0 = t; t < t0 + 1.0; t += 0.02) c = sb.update(at(t, -1.0 + 0.05 * (t - t0), 0.15, 0.0, 0.05, 0.0));
  ASSERT_EQ(c.mode, SwimBackMode::kSwim) << c.note;
  EXPECT_NEAR(c.target.y(), 0.0, 1e-9);
  EXPECT_GT(c.target.x(), -1.0);
  EXPECT_GT(c.params.offset(0), handGait().offset(0));
  // Swimming along it at 0.2 m/s: the glide starts where a glide of glide_time from that speed ends
  // at the start (3 s * 0.2 m/s = 0.6 m before it).
  const double approach_from = t;
  c = feed(sb, &t, -0.95, 0.0, 0.0, 0.2, 0.0, 5.0);
  ASSERT_EQ(c.mode, SwimBackMode::kGlide) << c.note;
  EXPECT_THAT(c.note, HasSubstr("gliding to the start"));
  EXPECT_NEAR(-0.95 + 0.2 * (t - 0.02 - approach_from), -0.6, 0.05);
  // At rest near the start (the head turned back as the body straightened): ready.
  c = feed(sb, &t, 0.05, 0.02, 0.05, 0.0, 0.0, 3.0);
  ASSERT_EQ(c.mode, SwimBackMode::kReady) << c.note;
  EXPECT_THAT(c.note, HasSubstr("at the start"));
  EXPECT_TRUE(sb.atStart(at(t, 0.05, 0.02, 0.05)));
}

// Facing almost away from the start heading, a fish may turn either way: it turns the way the turning
// point was planned for (left, before any turn), the long way round if need be, and keeps turning
// until the start heading (a turn against the error used to end at once).
TEST(SwimBack, FacingAwayItTurnsThePlannedWayTheLongWayRound) {
  SwimBackConfig config;
  config.exit_travel = 0.6;
  SwimBack sb(config, handGait(), Pose2D{0.0, 0.0, 0.0}, kTank);
  double t = 0.0;
  SwimBackCommand c = feed(sb, &t, -1.45, 0.0, 2.9, 0.2, 0.0, 10.0);
  ASSERT_EQ(c.mode, SwimBackMode::kGlide) << c.note;
  c = feed(sb, &t, -0.6, 0.0, 2.9, 0.0, 0.0, 3.0);  // at rest, the start heading 2.9 rad to its right
  ASSERT_EQ(c.mode, SwimBackMode::kSwim) << c.note;
  EXPECT_THAT(c.note, HasSubstr("turning on the spot"));
  EXPECT_LT(c.params.offset(0), handGait().offset(0));  // left: every offset lowered
  // Half-way round the long way (heading 4.6 rad): still turning, not gliding.
  for (const double t0 = t; t < t0 + 2.0; t += 0.02) c = sb.update(at(t, -0.6, 0.0, 2.9 + 1.7 * (t - t0) / 2.0));
  EXPECT_EQ(c.mode, SwimBackMode::kSwim) << c.note;
  EXPECT_LT(c.params.offset(0), handGait().offset(0));
  EXPECT_NEAR(c.params.amplitude(0), config.turn_amplitude * handGait().amplitude(0), 1e-12);  // the spin's
}

TEST(SwimBack, RestAwayFromTheStartIsAFailureAndAfterMaxFailuresTheOperatorIsAsked) {
  SwimBackConfig config;
  config.max_failures = 2;
  config.exit_travel = 0.6;
  SwimBack sb(config, handGait(), Pose2D{0.0, 0.0, 0.0}, kTank);
  double t = 0.0;
  for (int attempt = 1; attempt <= 2; ++attempt) {
    SwimBackCommand c = feed(sb, &t, -1.45, 0.0, 0.0, 0.2, 0.0, 10.0);
    ASSERT_EQ(c.mode, SwimBackMode::kGlide) << attempt;
    // It stops 1 m to the side of the turning point.
    c = feed(sb, &t, -0.6, 1.0, 0.0, 0.0, 0.0, 3.0);
    EXPECT_THAT(c.note, HasSubstr(attempt == 1 ? "attempt 1 of 2 failed" : "attempt 2 of 2 failed"));
    EXPECT_EQ(sb.failures(), attempt);
    if (attempt == 1) {
      EXPECT_EQ(c.mode, SwimBackMode::kSwim);
    } else {
      EXPECT_EQ(c.mode, SwimBackMode::kOperator);
      EXPECT_THAT(c.note, HasSubstr("operator"));
    }
  }
  // It stays with the operator until a new leg begins.
  EXPECT_EQ(sb.update(at(t + 1.0, 0.0, 0.0, 0.0)).mode, SwimBackMode::kOperator);
  sb.begin(t + 1.0);
  EXPECT_EQ(sb.failures(), 0);
  EXPECT_EQ(sb.update(at(t + 1.02, 3.0, 0.0, 0.0)).mode, SwimBackMode::kSwim);
}

// A wall, or a longer coast than learnt, stopped it behind its turning point: it turns from there
// (the approach steers the longer last stretch) instead of failing and swimming back into the wall.
TEST(SwimBack, StoppedBehindItsTurningPointItTurnsFromThere) {
  SwimBackConfig config;
  config.exit_travel = 0.6;  // the turning point (-0.6, 0)
  SwimBack sb(config, handGait(), Pose2D{0.0, 0.0, 0.0}, kTank);
  double t = 0.0;
  SwimBackCommand c = feed(sb, &t, 1.0, 0.0, M_PI, -0.2, 0.0, 10.0);
  ASSERT_EQ(c.mode, SwimBackMode::kGlide) << c.note << " t " << t << " target " << c.target.transpose();
  c = feed(sb, &t, -1.3, 0.2, M_PI, 0.0, 0.0, 3.0);  // 0.7 m behind it, 0.2 m to the side
  EXPECT_EQ(c.mode, SwimBackMode::kSwim) << c.note;
  EXPECT_THAT(c.note, HasSubstr("turning on the spot"));
  EXPECT_EQ(sb.failures(), 0);
  // Short of it by as much, it has not reached the point: that is a failure.
  SwimBack short_of_it(config, handGait(), Pose2D{0.0, 0.0, 0.0}, kTank);
  t = 0.0;
  c = feed(short_of_it, &t, 3.0, 0.0, M_PI, -0.2, 0.0, 20.0);
  ASSERT_EQ(c.mode, SwimBackMode::kGlide) << c.note;
  c = feed(short_of_it, &t, 0.1, 0.0, M_PI, 0.0, 0.0, 3.0);
  EXPECT_THAT(c.note, HasSubstr("attempt 1 of 8 failed: stopped at"));
}

TEST(SwimBack, AnAttemptThatNeverGetsThereTimesOut) {
  SwimBackConfig config;
  config.attempt_timeout = 5.0;
  SwimBack sb(config, handGait(), Pose2D{0.0, 0.0, 0.0}, kTank);
  double t = 0.0;
  SwimBackCommand c = feed(sb, &t, 3.0, 2.0, 1.0, 0.0, 0.0, 6.0);  // stuck
  EXPECT_EQ(sb.failures(), 1);
  EXPECT_THAT(c.note, HasSubstr("attempt_timeout"));
  EXPECT_EQ(c.mode, SwimBackMode::kSwim);
}

TEST(SwimBack, AFishPlacedAtTheStartIsOnlyLetComeToRest) {
  SwimBack sb(SwimBackConfig{}, handGait(), Pose2D{0.0, 0.0, 0.0}, kTank);
  double t = 0.0;
  SwimBackCommand c = feed(sb, &t, 0.05, -0.05, 0.1, 0.0, 0.0, 1.0);
  ASSERT_EQ(c.mode, SwimBackMode::kGlide);
  c = feed(sb, &t, 0.05, -0.05, 0.1, 0.0, 0.0, 3.0);
  EXPECT_EQ(c.mode, SwimBackMode::kReady) << c.note;
  EXPECT_EQ(sb.failures(), 0);
}

TEST(SwimBack, RefusesANonFiniteState) {
  SwimBack sb(SwimBackConfig{}, handGait(), Pose2D{0.0, 0.0, 0.0}, kTank);
  EXPECT_THROW(sb.update(at(0.0, std::nan(""), 0.0, 0.0)), std::invalid_argument);
}

TEST(FramedTask, MovesTheTargetsRigidlyWithTheActualStart) {
  TaskSpec task;
  task.start = Pose2D{0.0, 0.0, 0.0};
  task.targets = {{4.0, 0.0}, {4.0, 2.0}};
  const Pose2D actual{0.1, -0.05, 0.2};
  const TaskSpec f = framedTask(task, actual);
  EXPECT_EQ(f.start.x, actual.x);
  EXPECT_EQ(f.start.yaw, actual.yaw);
  EXPECT_NEAR(f.targets[0].x(), 0.1 + 4.0 * std::cos(0.2), 1e-12);
  EXPECT_NEAR(f.targets[0].y(), -0.05 + 4.0 * std::sin(0.2), 1e-12);
  EXPECT_NEAR((f.targets[1] - f.targets[0]).norm(), 2.0, 1e-12);
  const TaskSpec same = framedTask(task, task.start);
  EXPECT_NEAR((same.targets[1] - task.targets[1]).norm(), 0.0, 1e-12);
}

// An episode of task 1 (the hand gait, to (4, 0)) in a simulator with the tank's walls, ended where
// a swim back begins.
class SwimBackRollout : public ::testing::Test {
 protected:
  static FishSimOptions walled() {
    FishSimOptions options;
    options.walls = kTank;
    return options;
  }
  void SetUp() override {
    Rollout first(sim, task);
    Rollout::Options o;
    o.capture_end = true;
    r1 = first.run(gait, o);
  }
  const TaskSpec task = loadTaskSpec(std::string(ASC_FISH_SOURCE_DIR) + "/config/task1.yaml");
  FishSim sim{defaultModelPath(), walled()};
  const CpgParams gait = handGait();
  RolloutResult r1;
};

// The swim back from where the episode ended, and a second episode from where the fish came to rest.
TEST_F(SwimBackRollout, BringsTheFishBackWithinTheTolerancesAndTheNextEpisodeGoesOnFromThere) {
  ASSERT_TRUE(r1.metrics.success);
  ASSERT_TRUE(r1.end);
  SwimBackConfig config;
  SwimBack sb(config, gait, task.start, kTank);
  const SwimBackLeg leg = runSwimBack(sim, *r1.end, sb, 900.0);
  for (const std::string& n : leg.notes) std::printf("  %s\n", n.c_str());
  std::printf("leg: %.1f s, %.1f J, %d attempts, rest at (%.3f, %.3f, %.3f)\n", leg.time_s, leg.energy_j,
              leg.attempts, leg.next.pose.x, leg.next.pose.y, leg.next.pose.yaw);
  ASSERT_EQ(leg.outcome, SwimBackMode::kReady);
  EXPECT_LE(std::hypot(leg.next.pose.x, leg.next.pose.y), config.position_tolerance);
  EXPECT_LE(std::abs(std::remainder(leg.next.pose.yaw, 2 * M_PI)), config.heading_tolerance);
  EXPECT_GT(leg.energy_j, 0.0);
  // The fish is at rest there, its joints at the safe pose.
  sim.restore(*leg.next.sim);
  const FishState rest = sim.observe();
  EXPECT_LT(std::hypot(rest.vx_world, rest.vy_world), 0.03);
  EXPECT_LT(rest.q.cwiseAbs().maxCoeff(), 0.02);
  // The next episode goes on from there, framed from that start: the open-loop gait swims its route
  // (whether it hits the 0.1 m target depends on the body wave it starts in: swim_back_spread).
  const TaskSpec framed = framedTask(task, leg.next.pose);
  Rollout second(sim, framed);
  Rollout::Options o2;
  o2.start = &leg.next;
  const RolloutResult r2 = second.run(gait, o2);
  EXPECT_NE(r2.metrics.reason, DoneReason::kDiverged);
  EXPECT_GT(r2.metrics.progress_m, 0.9 * 4.0) << r2.metrics.summary();
  EXPECT_NEAR(r2.metrics.score, r1.metrics.score, 0.1 * std::abs(r1.metrics.score));
}

// Seen through the rehearsal tank's motion capture and tracker_odom's filter (25 Hz, noise, latency,
// dropouts), as the trainer sees it, the fish still gets back; a tracker that never has the fish
// holds it at the safe pose for the whole leg, and the leg ends without a start.
TEST_F(SwimBackRollout, ThroughTheTankTrackerItGetsBackAndALostTrackerHoldsTheFish) {
  ASSERT_TRUE(r1.end);
  const SwimBackConfig config = SwimBackConfig::forStartTolerance(0.2);
  SwimBack sb(config, gait, task.start, kTank);
  const SwimBackLeg leg = runSwimBack(sim, *r1.end, sb, 900.0, false, SwimBackTracking{});
  for (const std::string& n : leg.notes) std::printf("  %s\n", n.c_str());
  std::printf("leg: %.1f s, %d attempts, held %.2f s\n", leg.time_s - r1.end->sim->time, leg.attempts, leg.held_s);
  ASSERT_EQ(leg.outcome, SwimBackMode::kReady);
  EXPECT_LE(std::hypot(leg.next.pose.x, leg.next.pose.y), config.position_tolerance + 0.03);  // the truth, not the estimate
  EXPECT_LE(std::abs(std::remainder(leg.next.pose.yaw, 2 * M_PI)), config.heading_tolerance + 0.1);

  SwimBackTracking lost;
  lost.emulator.dropout_probability = 0.999;
  lost.emulator.dropout_burst = 100.0;
  SwimBack blind(config, gait, task.start, kTank);
  const SwimBackLeg held = runSwimBack(sim, *r1.end, blind, 5.0, true, lost);
  EXPECT_EQ(held.outcome, SwimBackMode::kOperator);
  EXPECT_NEAR(held.held_s, 5.0, 0.05);
  EXPECT_TRUE(held.notes.empty());
  // Held: every servo on its way to the safe pose at the mux's rated speed from the first tick, and there.
  ASSERT_FALSE(held.trajectory.empty());
  for (std::size_t k = 1; k < held.trajectory.size(); ++k) {
    ASSERT_LE(held.trajectory[k].command.cwiseAbs().maxCoeff(), held.trajectory[k - 1].command.cwiseAbs().maxCoeff() + 1e-12) << k;
  }
  EXPECT_EQ(held.trajectory.back().command.cwiseAbs().maxCoeff(), 0.0);
}

}  // namespace
}  // namespace asc_fish

// Recordings: cleaning messy tracker data, refusing what cannot be repaired (naming topic and time),
// and replay reproducing a simulated recording exactly, delay included.
#include <gtest/gtest.h>

#include <string>

#include "asc_fish/core/sim/fish_sim.h"
#include "asc_fish/core/sysid/recording.h"
#include "asc_fish/core/sysid/replay.h"
#include "asc_fish/core/sim/sim_recording.h"
#include "asc_fish/core/cpg/travelling_wave.h"

using namespace asc_fish;

namespace {

Recording swimRecording(double seconds, int delay = 0) {
  FishSim sim(defaultModelPath());
  return simulateRecording(&sim, handGait(), seconds, "test run", delay, Pose2D{0.5, -0.2, 0.3});
}

std::string cleaningError(const Recording& r, const CleaningOptions& options = {}) {
  try {
    cleanRecording(r, options, nullptr);
  } catch (const RecordingError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Replay, ReproducesASimulatedRecordingWithItsDelay) {
  for (int delay : {0, 2}) {
    const Recording rec = swimRecording(3.0, delay);
    FishSim sim(defaultModelPath());
    const SimTrajectory traj = replay(&sim, rec, delay);
    ASSERT_TRUE(traj.ok) << traj.message;
    ASSERT_EQ(traj.pose.size(), rec.poses.size());
    for (std::size_t i = 0; i < rec.poses.size(); ++i) {
      EXPECT_NEAR(traj.t[i], rec.poses[i].t, 1e-9);
      EXPECT_NEAR(traj.pose[i].x, rec.poses[i].pose.x, 1e-12) << "delay " << delay << " sample " << i;
      EXPECT_NEAR(traj.pose[i].yaw, rec.poses[i].pose.yaw, 1e-12);
    }
    // The wrong delay does not reproduce it: the replay really applies the delay.
    FishSim other(defaultModelPath());
    const SimTrajectory wrong = replay(&other, rec, delay + 1);
    double worst = 0.0;
    for (std::size_t i = 0; i < rec.poses.size(); ++i) worst = std::max(worst, std::abs(wrong.pose[i].y - rec.poses[i].pose.y));
    EXPECT_GT(worst, 1e-5);
  }
}

TEST(CleanRecording, DropsTrackerOutliersAndBridgesDroppedMessages) {
  const Recording clean = swimRecording(4.0);
  Recording messy = clean;
  // Half-metre jumps of the tracker, a wrong heading, and every fifth pose and some commands lost.
  for (std::size_t i : {20u, 21u, 90u, 150u}) messy.poses[i].pose.x += 0.5;
  messy.poses[120].pose.yaw += 2.0;
  Recording thinned = messy;
  thinned.poses.clear();
  for (std::size_t i = 0; i < messy.poses.size(); ++i) {
    if (i % 5 != 3) thinned.poses.push_back(messy.poses[i]);
  }
  thinned.commands.erase(thinned.commands.begin() + 50, thinned.commands.begin() + 53);
  CleaningReport report;
  const Recording out = cleanRecording(thinned, {}, &report);
  EXPECT_EQ(report.pose_outliers, 5);
  EXPECT_NEAR(report.longest_command_gap, 0.08, 1e-9);
  for (const auto& p : out.poses) {
    const Pose2D truth = poseAt(clean.poses, p.t);
    EXPECT_NEAR(p.pose.x, truth.x, 1e-9) << p.t;
    EXPECT_NEAR(p.pose.yaw, truth.yaw, 1e-9) << p.t;
  }
}

TEST(CleanRecording, ClockJumpNamesTopicAndTime) {
  Recording r = swimRecording(3.0);
  for (std::size_t i = 100; i < r.poses.size(); ++i) r.poses[i].t -= 1.5;  // the tracker's clock steps back
  const std::string what = cleaningError(r);
  EXPECT_NE(what.find("/fish/odom"), std::string::npos) << what;
  EXPECT_NE(what.find("t = 1.98"), std::string::npos) << what;
  EXPECT_NE(what.find("back"), std::string::npos) << what;

  Recording gap = swimRecording(4.0);
  for (std::size_t i = 60; i < gap.commands.size(); ++i) gap.commands[i].t += 5.0;  // forward jump
  const std::string gap_what = cleaningError(gap);
  EXPECT_NE(gap_what.find("/fish/servo_command"), std::string::npos) << gap_what;
  EXPECT_NE(gap_what.find("t = 1.18"), std::string::npos) << gap_what;
}

TEST(CleanRecording, MissingTopicOrTooLittleOverlapIsNamed) {
  Recording r = swimRecording(3.0);
  r.poses.clear();
  EXPECT_NE(cleaningError(r).find("no messages on topic /fish/odom"), std::string::npos) << cleaningError(r);
  Recording s = swimRecording(3.0);
  s.commands.clear();
  EXPECT_NE(cleaningError(s).find("/fish/servo_command"), std::string::npos);
  Recording short_overlap = swimRecording(3.0);
  short_overlap.poses.resize(40);  // 0.8 s of poses
  EXPECT_NE(cleaningError(short_overlap).find("overlap"), std::string::npos) << cleaningError(short_overlap);
  Recording nan = swimRecording(3.0);
  nan.poses[7].pose.y = std::nan("");
  EXPECT_NE(cleaningError(nan).find("not finite"), std::string::npos);
}

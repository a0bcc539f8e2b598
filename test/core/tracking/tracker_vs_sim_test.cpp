// The tracker path against the simulator's own odometry: the fish swims the hand gait, its true
// states go through the tank's TrackerEmulator (default rate, noise, latency and dropouts) into
// PoseTracker, and each estimate is compared with the truth at the same stamp. The errors printed
// here are the figures of docs/tracker.md.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "asc_fish/core/cpg/cpg_params.h"
#include "asc_fish/core/cpg/hopf_cpg.h"
#include "asc_fish/core/sim/fish_sim.h"
#include "asc_fish/core/tracking/pose_tracker.h"
#include "asc_fish/core/tracking/tracker_emulator.h"

namespace asc_fish {
namespace {

const MarkerOffset kMarker{-0.04, 0.0, 0.0};  // a rigid body 4 cm behind the nose

// 30 s of the hand gait, the true state at every 50 Hz tick.
const std::vector<FishState>& swim() {
  static const std::vector<FishState> states = [] {
    FishSim sim(defaultModelPath());
    sim.reset();
    HopfCpg cpg(loadCpgParams(std::string(ASC_FISH_SOURCE_DIR) + "/config/cpg_hand_gait.yaml"));
    cpg.reset();
    std::vector<FishState> out{sim.observe()};
    const double dt = sim.controlPeriod();
    for (int k = 0; k < 1500; ++k) {
      const StepStatus st = sim.step(cpg.step(dt));
      if (!st.ok) throw std::runtime_error(st.message);
      out.push_back(sim.observe());
    }
    return out;
  }();
  return states;
}

struct Errors {
  double velocity = 0.0;  // RMS of |v_world - truth| (m/s)
  double forward = 0.0, lateral = 0.0;  // RMS, body frame (m/s)
  double position = 0.0;  // RMS of the nose's distance (m)
  double heading = 0.0;   // rad
  double yaw_rate = 0.0;  // rad/s
  double mean_speed = 0.0;  // the truth's, for scale
  std::size_t estimates = 0, poses = 0, lost = 0;  // lost: samples the tracker dropped
  PoseTrackerCounts counts;
};

// The swim through an emulated tracker and the filter; errors after the first 2 s (the start-up).
Errors track(const TrackerEmulatorOptions& emulated, const PoseTrackerOptions& filter) {
  const std::vector<FishState>& truth = swim();
  TrackerEmulator tracker(emulated);
  PoseTracker estimator(filter);
  Errors e;
  double speed = 0.0;
  std::size_t n = 0;
  for (const FishState& now : truth) {
    tracker.addTruth(now.time, now.pose);
    for (const StampedPose& p : tracker.takeDue(now.time)) {
      ++e.poses;
      const PoseTracker::Result r = estimator.add(p);
      if (!r.estimate) continue;
      ++e.estimates;
      // The truth at the estimate's stamp (a pose's, which the emulator took at a tick's time).
      const FishState& s = truth[static_cast<std::size_t>(std::lround(r.estimate->time / 0.02))];
      EXPECT_NEAR(s.time, r.estimate->time, 1e-9);
      if (s.time < 2.0) continue;
      const FishState& x = *r.estimate;
      e.velocity += std::pow(x.vx_world - s.vx_world, 2) + std::pow(x.vy_world - s.vy_world, 2);
      e.forward += std::pow(x.v_forward - s.v_forward, 2);
      e.lateral += std::pow(x.v_lateral - s.v_lateral, 2);
      e.position += std::pow(x.pose.x - s.pose.x, 2) + std::pow(x.pose.y - s.pose.y, 2);
      e.heading += std::pow(std::remainder(x.pose.yaw - s.pose.yaw, 2.0 * M_PI), 2);
      e.yaw_rate += std::pow(x.yaw_rate - s.yaw_rate, 2);
      speed += std::hypot(s.vx_world, s.vy_world);
      ++n;
    }
  }
  for (double* v : {&e.velocity, &e.forward, &e.lateral, &e.position, &e.heading, &e.yaw_rate}) *v = std::sqrt(*v / n);
  e.mean_speed = speed / n;
  e.counts = estimator.counts();
  e.lost = tracker.dropped();
  return e;
}

void print(const char* label, const Errors& e) {
  std::printf("%-28s velocity %.4f m/s (forward %.4f, lateral %.4f)  position %.4f m  heading %.4f rad  "
              "yaw rate %.3f rad/s  | mean speed %.3f m/s, %zu poses, %zu estimates, %zu dropouts, %zu outliers\n",
              label, e.velocity, e.forward, e.lateral, e.position, e.heading, e.yaw_rate, e.mean_speed, e.poses,
              e.estimates, e.counts.dropouts, e.counts.outliers);
}

TrackerEmulatorOptions emulatorDefaults() {
  TrackerEmulatorOptions o;
  o.marker = kMarker;
  return o;
}
PoseTrackerOptions filterDefaults() {
  PoseTrackerOptions o;
  o.marker = kMarker;
  return o;
}

TEST(TrackerVsSim, DefaultTrackerRecoversTheSwim) {
  const Errors e = track(emulatorDefaults(), filterDefaults());
  print("25 Hz, default noise", e);
  // The swim is a real one, and most poses give an estimate (dropouts cost a few).
  EXPECT_GT(e.mean_speed, 0.1);
  EXPECT_GT(e.estimates, 0.8 * 30 * 25);
  // The tracker's 0.2 s dropouts happened, and the 0.5 s timeout bridged every one.
  EXPECT_GT(e.lost, 30u);
  EXPECT_EQ(e.counts.dropouts, 0u);
  EXPECT_EQ(e.counts.acquisitions, 1u);
  EXPECT_EQ(e.counts.outliers, 0u);  // noise alone never trips the gate
  // Bounds above the measured figures (docs/tracker.md: 0.058 m/s, 3.5 mm, 0.020 rad), below the
  // head's sideways swing (0.22 m/s RMS) and the tracker's own noise.
  EXPECT_LT(e.velocity, 0.09);
  EXPECT_LT(e.position, 0.0045);
  EXPECT_LT(e.heading, 0.025);
}

TEST(TrackerVsSim, TwiceTheNoise) {
  TrackerEmulatorOptions o = emulatorDefaults();
  o.position_noise *= 2.0;
  o.heading_noise *= 2.0;
  const Errors e = track(o, filterDefaults());
  print("25 Hz, 2x noise", e);
  EXPECT_EQ(e.counts.outliers, 0u);
  EXPECT_LT(e.velocity, 0.13);
  EXPECT_LT(e.heading, 0.04);
}

TEST(TrackerVsSim, JumpsInTheStreamAreRejected) {
  // Every 50th pose displaced by 0.5 m (a reflection taken for the marker): each one refused, and
  // the estimate as good as on the same stream without them.
  const std::vector<FishState>& truth = swim();
  double rms[2] = {0.0, 0.0};
  for (int jumping : {0, 1}) {
    TrackerEmulator tracker(emulatorDefaults());
    PoseTracker estimator(filterDefaults());
    std::size_t poses = 0, jumps = 0, n = 0;
    for (const FishState& now : truth) {
      tracker.addTruth(now.time, now.pose);
      for (StampedPose p : tracker.takeDue(now.time)) {
        if (++poses % 50 == 0 && jumping) {
          p.marker.x += 0.5;
          ++jumps;
        }
        const PoseTracker::Result r = estimator.add(p);
        if (!r.estimate || r.estimate->time < 2.0) continue;
        const FishState& s = truth[static_cast<std::size_t>(std::lround(r.estimate->time / 0.02))];
        rms[jumping] += std::pow(r.estimate->pose.x - s.pose.x, 2) + std::pow(r.estimate->pose.y - s.pose.y, 2);
        ++n;
      }
    }
    rms[jumping] = std::sqrt(rms[jumping] / n);
    EXPECT_EQ(estimator.counts().outliers, jumps);
    EXPECT_EQ(estimator.counts().of(PoseRejection::kJump), jumps);
    if (jumping) {
      EXPECT_GT(jumps, 10u);
    }
  }
  EXPECT_LT(rms[1], 1.1 * rms[0]) << rms[0];
}

// The window and order trade-off on this swim (the figures of docs/tracker.md): for every window
// and order, the estimate at the window's middle pose beats the one at the newest pose, which lags
// the head's swing; this is why the default is centred.
TEST(TrackerVsSim, CentredEstimateBeatsTheNewestPose) {
  for (int order : {1, 2}) {
    for (double window : {0.08, 0.12, 0.16, 0.2, 0.24, 0.32, 0.4}) {
      if (order == 2 && window < 0.1) continue;  // three poses: a parabola through them, no fit
      for (double noise : {1.0, 2.0}) {
        PoseTrackerOptions f = filterDefaults();
        f.fit_order = order;
        f.window = window;
        TrackerEmulatorOptions o = emulatorDefaults();
        o.position_noise *= noise;
        o.heading_noise *= noise;
        Errors at[2];
        for (int centred : {0, 1}) {
          f.delay = centred ? 0.5 * window : 0.0;
          at[centred] = track(o, f);
          char label[64];
          std::snprintf(label, sizeof label, "order %d window %.2f delay %.2f noise %.0fx", order, window, f.delay,
                        noise);
          print(label, at[centred]);
        }
        EXPECT_LT(at[1].velocity, at[0].velocity) << order << " " << window << " " << noise;
      }
    }
  }
}

}  // namespace
}  // namespace asc_fish

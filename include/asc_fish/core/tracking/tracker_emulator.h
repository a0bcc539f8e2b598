#pragma once
// TrackerEmulator: what a real tracker makes of the fish's true motion, for the rehearsal tank and
// the tests of PoseTracker. It samples the true head pose at its own rate (the first true state at
// or after each sample time, so a tracker slower than the simulator takes every n-th state), reports
// the marker's pose (MarkerOffset) with Gaussian position and heading noise, stamped with the time
// it was taken, and hands each sample out `latency` seconds later. A sample starts a dropout with
// `dropout_probability`: it and every sample for the next `dropout_burst` seconds are lost (a marker
// occluded, a camera frame without the tag). Seeded: one seed, one sequence.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <vector>

#include "asc_fish/core/tracking/pose_tracker.h"
#include "asc_fish/core/util/random.h"

namespace asc_fish {

struct TrackerEmulatorOptions {
  double rate = 25.0;               // Hz
  double position_noise = 0.003;    // m, standard deviation per axis
  double heading_noise = 0.02;      // rad, standard deviation
  double latency = 0.03;            // s from a sample's stamp to its release
  double dropout_probability = 0.02;  // per sample
  double dropout_burst = 0.2;       // s
  std::uint64_t seed = 1;
  MarkerOffset marker;
};

class TrackerEmulator {
 public:
  // Throws std::invalid_argument naming the option out of range.
  explicit TrackerEmulator(const TrackerEmulatorOptions& options = TrackerEmulatorOptions());

  // The true head pose at time t (non-decreasing; an earlier t, a simulator reset, restarts the
  // sampling there and drops the samples not yet released).
  void addTruth(double t, const Pose2D& head);
  // The samples whose release time (stamp + latency) is at or before `now`, in stamp order.
  std::vector<StampedPose> takeDue(double now);

  std::size_t taken() const { return taken_; }
  std::size_t dropped() const { return dropped_; }
  const TrackerEmulatorOptions& options() const { return options_; }

 private:
  TrackerEmulatorOptions options_;
  Rng rng_;
  bool started_ = false;
  double last_truth_ = 0.0;
  double next_sample_ = 0.0;   // s, the next sample time
  double dropout_until_ = 0.0;  // s, samples before it are lost
  std::deque<StampedPose> pending_;
  std::size_t taken_ = 0, dropped_ = 0;
};

}  // namespace asc_fish

#pragma once
// Replaying a recording in the simulator: the fish starts at rest at the tracked pose of the first
// control tick, and each control tick applies the command that was in effect then (the latest one
// sent at or before it, held across dropped messages), delayed by a whole number of ticks.
// The fish is assumed at rest with its joints at zero when the recording starts: record from rest.
#include <string>
#include <vector>

#include "asc_fish/core/sim/fish_sim.h"
#include "asc_fish/core/sysid/recording.h"

namespace asc_fish {

struct SimTrajectory {
  std::vector<double> t;      // recording's clock
  std::vector<Pose2D> pose;   // head frame after each tick (t[0]: the start pose)
  std::vector<JointVector> q;
  bool ok = true;             // false: the simulation diverged at t.back()
  std::string message;
};

// Runs rec (cleaned) through sim, which keeps its model; sim is reset. delay_ticks >= 0: before the
// first command takes effect the servos hold zero, the fish's safe pose.
SimTrajectory replay(FishSim* sim, const Recording& rec, int delay_ticks);

// Pose of a simulated trajectory at time t (linear, heading on the circle; clamped to its span).
Pose2D poseAt(const SimTrajectory& traj, double t);

}  // namespace asc_fish

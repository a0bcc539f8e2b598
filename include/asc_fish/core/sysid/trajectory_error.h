#pragma once
// How far a replayed trajectory is from the tracked one: position, heading and velocity at every
// tracked sample, each divided by a scale (what counts as "one unit of error"), so they can be
// summed in one least-squares cost. Velocity is the displacement over a window (default 1 s, about
// one tail beat): the within-beat wiggle of the nose is noise for a tracker, the mean swimming
// velocity is what a model must get right.
#include <string>
#include <vector>

#include "asc_fish/core/sysid/recording.h"
#include "asc_fish/core/sysid/replay.h"

namespace asc_fish {

struct ErrorScales {
  double position = 0.05;   // m
  double heading = 0.1;     // rad
  double velocity = 0.01;   // m/s
  double velocity_window = 1.0;  // s
  // Throws std::invalid_argument naming the field unless all are positive and finite.
  void validate() const;
};

struct TrajectoryErrorSummary {
  int samples = 0;                   // tracked poses compared
  int velocity_samples = 0;
  double rms_position = 0.0;         // m
  double rms_heading = 0.0;          // rad
  double mean_velocity_error = 0.0;  // m/s, mean |v_sim - v_tracked| (vectors)
  double mean_speed_error = 0.0;     // m/s, mean | |v_sim| - |v_tracked| |
  double mean_tracked_speed = 0.0;   // m/s, for scale
  double final_position_error = 0.0; // m
};

// Appends the scaled residuals of one recording (x, y, heading at each tracked pose; vx, vy where
// the window fits) to residuals; summary (may be null) gets the unscaled statistics. A diverged
// simulation (traj.ok false) keeps its last pose, which makes its error large but finite.
void appendTrajectoryResiduals(const Recording& rec, const SimTrajectory& traj, const ErrorScales& scales,
                               std::vector<double>* residuals, TrajectoryErrorSummary* summary);

// Combines summaries of several recordings, weighting by their sample counts.
TrajectoryErrorSummary combine(const std::vector<TrajectoryErrorSummary>& parts);

}  // namespace asc_fish

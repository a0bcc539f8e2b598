#pragma once
// Reading an episode back from trajectory.csv (docs/formats.md), for the renderer and other tools.
// The reader is strict: a wrong header, a short or non-numeric row, a non-finite value or time
// going backwards is refused with the file and line in the message, so a tool never draws garbage.
#include <stdexcept>
#include <string>
#include <vector>

#include "asc_fish/core/sim/fish_types.h"

namespace asc_fish {

class TrajectoryError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One row of trajectory.csv, as needed to show the fish again.
struct TrajectorySample {
  double t = 0.0;
  Pose2D pose;  // head frame (the nose)
  JointVector q = JointVector::Zero();
  JointVector dq = JointVector::Zero();
  JointVector tau = JointVector::Zero();
  double energy = 0.0;
  JointVector command = JointVector::Zero();
};

// The header line of docs/formats.md.
const char* trajectoryColumns();

// Throws TrajectoryError ("<path>:<line>: ...") on any bad input; at least one row is required.
std::vector<TrajectorySample> readTrajectoryCsv(const std::string& path);
// The same from text already in memory; `origin` names it in messages.
std::vector<TrajectorySample> parseTrajectoryCsv(const std::string& text, const std::string& origin);

// Index of the last sample at or before time t (0 before the start, the last one after the end).
std::size_t sampleIndexAt(const std::vector<TrajectorySample>& samples, double t);

}  // namespace asc_fish

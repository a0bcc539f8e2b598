#pragma once
// Where the tracked marker (a rigid body of motion-capture balls, a fiducial) sits on the fish: its
// pose in the head frame (origin at the nose, x forward, y left). A tracker reports the marker; the
// fish's state is of the head frame, so both ends of a tracker convert with the same offset.
#include "asc_fish/core/sim/fish_types.h"

namespace asc_fish {

struct MarkerOffset {
  double x = 0.0;    // m, forward of the nose (negative: behind it)
  double y = 0.0;    // m, left
  double yaw = 0.0;  // rad, the marker's x axis from the head's
};

// The marker's world pose when the head frame is at `head`.
Pose2D markerPose(const Pose2D& head, const MarkerOffset& marker);
// The head frame's world pose when the marker is at `marker_pose` (the inverse of markerPose).
Pose2D headPose(const Pose2D& marker_pose, const MarkerOffset& marker);

}  // namespace asc_fish

#include "asc_fish/core/tracking/marker_offset.h"

#include <cmath>

namespace asc_fish {

Pose2D markerPose(const Pose2D& head, const MarkerOffset& m) {
  const double c = std::cos(head.yaw), s = std::sin(head.yaw);
  return {head.x + c * m.x - s * m.y, head.y + s * m.x + c * m.y, std::remainder(head.yaw + m.yaw, 2.0 * M_PI)};
}

Pose2D headPose(const Pose2D& marker_pose, const MarkerOffset& m) {
  const double yaw = std::remainder(marker_pose.yaw - m.yaw, 2.0 * M_PI);
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {marker_pose.x - (c * m.x - s * m.y), marker_pose.y - (s * m.x + c * m.y), yaw};
}

}  // namespace asc_fish

#include "asc_fish/core/episode/path.h"

#include <cmath>
#include <sstream>

namespace asc_fish {
namespace {
std::string point(const Eigen::Vector2d& p) {
  std::ostringstream s;
  s << "(" << p.x() << ", " << p.y() << ")";
  return s.str();
}
}  // namespace

WaypointEvent waypointEvent(const Eigen::Vector2d& nose, const Eigen::Vector2d& target,
                            const Eigen::Vector2d& leg_start, double reach_radius) {
  if ((target - nose).norm() <= reach_radius) return WaypointEvent::kReached;
  const Eigen::Vector2d leg = target - leg_start;
  return (nose - target).dot(leg) > 0.0 ? WaypointEvent::kMissed : WaypointEvent::kNone;
}

void validateWaypoints(const Eigen::Vector2d& start, const std::vector<Eigen::Vector2d>& waypoints,
                       double reach_radius, const std::string& who) {
  if (waypoints.empty()) throw TaskError(who + "the path has no waypoint (it needs at least one)");
  if (!start.allFinite()) throw TaskError(who + "the start " + point(start) + " is not finite");
  if (!std::isfinite(reach_radius) || reach_radius <= 0.0) {
    throw TaskError(who + "reach_radius must be finite and > 0");
  }
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    if (!waypoints[i].allFinite()) throw TaskError(who + "waypoint " + std::to_string(i) + " is not finite");
  }
  if ((waypoints.front() - start).norm() <= reach_radius) {
    throw TaskError(who + "waypoint 0 " + point(waypoints.front()) + " is within reach_radius " +
                    std::to_string(reach_radius) + " m of the start " + point(start));
  }
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if ((waypoints[i] - waypoints[j]).norm() <= reach_radius) {
        throw TaskError(who + "waypoint " + std::to_string(i) + " " + point(waypoints[i]) + " duplicates waypoint " +
                        std::to_string(j) + " " + point(waypoints[j]) + " (within reach_radius " +
                        std::to_string(reach_radius) + " m)");
      }
    }
  }
}

void validatePath(const TaskSpec& path) {
  path.validate();
  validateWaypoints(Eigen::Vector2d(path.start.x, path.start.y), path.targets, path.reach_radius,
                    "path '" + path.name + "': ");
}

TaskSpec segmentTask(const TaskSpec& path, int i, const Pose2D& start) {
  if (i < 0 || i >= static_cast<int>(path.targets.size())) {
    throw TaskError("path '" + path.name + "': no segment " + std::to_string(i));
  }
  TaskSpec t = path;
  t.name = path.name + "_segment" + std::to_string(i);
  t.start = start;
  t.targets = {path.targets[i]};
  t.validate();
  return t;
}

WaypointFollower::WaypointFollower(const Eigen::Vector2d& start, const std::vector<Eigen::Vector2d>& waypoints,
                                   double reach_radius)
    : start_(start), waypoints_(waypoints), reach_radius_(reach_radius) {
  validateWaypoints(start, waypoints, reach_radius, "");
}

WaypointEvent WaypointFollower::update(const Eigen::Vector2d& nose) {
  if (done_ || !nose.allFinite()) return WaypointEvent::kNone;
  const Eigen::Vector2d leg_start = index_ == 0 ? start_ : waypoints_[index_ - 1];
  const WaypointEvent e = waypointEvent(nose, waypoints_[index_], leg_start, reach_radius_);
  if (e == WaypointEvent::kNone) return e;
  if (e == WaypointEvent::kReached) ++reached_;
  if (index_ + 1 == static_cast<int>(waypoints_.size())) {
    done_ = true;
  } else {
    ++index_;
  }
  return e;
}

}  // namespace asc_fish

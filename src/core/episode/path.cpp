#include "asc_fish/core/episode/path.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "asc_fish/core/util/random.h"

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

int nearestWaypoint(const std::vector<Eigen::Vector2d>& waypoints, const Eigen::Vector2d& target, double* distance) {
  int best = 0;
  double d = waypoints.empty() ? 0.0 : (waypoints[0] - target).norm();
  for (std::size_t i = 1; i < waypoints.size(); ++i) {
    const double di = (waypoints[i] - target).norm();
    if (di < d) {
      d = di;
      best = static_cast<int>(i);
    }
  }
  if (distance) *distance = d;
  return best;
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

void validateRandomPathOptions(const RandomPathOptions& o) {
  const auto refuse = [](const std::string& why) { throw std::invalid_argument("random paths: " + why); };
  if (o.waypoints_min < 1 || o.waypoints_max < o.waypoints_min) {
    refuse("waypoints (--waypoints MIN,MAX) = " + std::to_string(o.waypoints_min) + "," +
           std::to_string(o.waypoints_max) + ": need 1 <= MIN <= MAX");
  }
  if (!std::isfinite(o.reach_radius) || o.reach_radius <= 0.0) refuse("reach radius (--reach) must be finite and > 0");
  if (!std::isfinite(o.leg_max) || !(o.leg_min > o.reach_radius) || o.leg_max < o.leg_min) {
    refuse("legs (--legs MIN,MAX) = " + point(Eigen::Vector2d(o.leg_min, o.leg_max)) +
           " m: need reach radius " + std::to_string(o.reach_radius) + " < MIN <= MAX, finite");
  }
  if (!(o.first_bearing >= 0.0 && o.first_bearing <= M_PI)) refuse("first bearing (--bearing) must be in 0..180 deg");
  if (!(o.max_turn >= 0.0 && o.max_turn <= M_PI)) refuse("turn (--turn) must be in 0..180 deg");
  if (!std::isfinite(o.time_limit) || o.time_limit <= 0.0) refuse("time limit (--time-limit) must be finite and > 0");
}

TaskSpec randomPath(const RandomPathOptions& o, std::uint64_t seed, int k) {
  validateRandomPathOptions(o);
  Rng rng(seed * 1000003ULL + static_cast<std::uint64_t>(k) + 17);
  for (;;) {
    TaskSpec t;
    t.name = "random" + std::to_string(seed) + "_" + std::to_string(k);
    t.reach_radius = o.reach_radius;
    t.time_limit = o.time_limit;
    t.reward = o.reward;
    const int n = o.waypoints_min + static_cast<int>(rng.uniformInt(static_cast<std::uint64_t>(o.waypoints_max - o.waypoints_min + 1)));
    double bearing = rng.uniform(-o.first_bearing, o.first_bearing);
    Eigen::Vector2d p(0, 0);
    for (int i = 0; i < n; ++i) {
      if (i > 0) bearing += rng.uniform(-o.max_turn, o.max_turn);
      p += rng.uniform(o.leg_min, o.leg_max) * Eigen::Vector2d(std::cos(bearing), std::sin(bearing));
      t.targets.push_back(p);
    }
    try {
      validatePath(t);
      return t;
    } catch (const TaskError&) {
      // a path that comes back within reach of an earlier waypoint: draw again
    }
  }
}

JointVector switchFade(const JointVector& u_new, const JointVector& d, double since_switch) {
  const double w = 1.0 - since_switch / kSwitchFadeSeconds;
  return w > 0.0 ? JointVector(u_new + d * w) : u_new;
}

WaypointFollower::WaypointFollower(const Eigen::Vector2d& start, const std::vector<Eigen::Vector2d>& waypoints,
                                   double reach_radius, int retries_after_miss)
    : waypoints_(waypoints), reach_radius_(reach_radius), retries_after_miss_(retries_after_miss), leg_start_(start) {
  validateWaypoints(start, waypoints, reach_radius, "");
  if (retries_after_miss < 0) {
    throw std::invalid_argument("retries_after_miss = " + std::to_string(retries_after_miss) + " must be >= 0");
  }
}

WaypointEvent WaypointFollower::update(const Eigen::Vector2d& nose) {
  if (done_ || !nose.allFinite()) return WaypointEvent::kNone;
  const WaypointEvent e = waypointEvent(nose, waypoints_[index_], leg_start_, reach_radius_);
  if (e == WaypointEvent::kNone) return e;
  leg_start_ = nose;
  if (e == WaypointEvent::kMissed && retries_ < retries_after_miss_) {
    ++retries_;
    ++total_retries_;
    return WaypointEvent::kRetry;
  }
  if (e == WaypointEvent::kReached) ++reached_;
  if (index_ + 1 == static_cast<int>(waypoints_.size())) {
    done_ = true;
  } else {
    ++index_;
    retries_ = 0;
  }
  return e;
}

}  // namespace asc_fish

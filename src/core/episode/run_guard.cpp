#include "asc_fish/core/episode/run_guard.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "asc_fish/core/util/to_text.h"

namespace asc_fish {
namespace {

// Positions and distances in the messages: centimetres are what an operator can act on.
std::string cm(double v) {
  char s[32];
  std::snprintf(s, sizeof s, "%.2f", v);
  return s;
}
std::string point(const Eigen::Vector2d& p) { return "(" + cm(p.x()) + ", " + cm(p.y()) + ")"; }

// Where the wall named `wall` is, for the message ("x = 5").
std::string wallLine(const TankWalls& t, const std::string& wall) {
  const double v = wall == "x_min" ? t.x_min : wall == "x_max" ? t.x_max : wall == "y_min" ? t.y_min : t.y_max;
  return std::string(1, wall[0]) + " = " + toText(v);
}

}  // namespace

OnDone parseOnDone(const std::string& text, const std::string& what) {
  if (text == "stop") return OnDone::kStop;
  if (text == "hold") return OnDone::kHold;
  if (text == "continue") return OnDone::kContinue;
  throw std::invalid_argument(what + " = '" + text + "' must be stop, hold or continue");
}

const char* toString(OnDone on_done) {
  switch (on_done) {
    case OnDone::kStop: return "stop";
    case OnDone::kHold: return "hold";
    case OnDone::kContinue: return "continue";
  }
  return "?";
}

const char* toString(RunState state) {
  switch (state) {
    case RunState::kFollowing: return "following";
    case RunState::kStopped: return "stopped";
    case RunState::kHolding: return "holding";
    case RunState::kReturning: return "returning";
    case RunState::kContinuing: return "continuing";
    case RunState::kFenced: return "fenced";
  }
  return "?";
}

void RunGuardConfig::validate() const {
  if (!std::isfinite(hold_radius) || !(hold_radius > 0.0)) {
    throw std::invalid_argument("hold_radius = " + toText(hold_radius) + " must be a distance > 0 (m)");
  }
  if (!fenced) return;
  fence.validate("tank");
  if (!std::isfinite(pose_timeout) || !(pose_timeout > 0.0)) {
    throw std::invalid_argument("pose_timeout = " + toText(pose_timeout) + " must be a time > 0 (s)");
  }
  if (!std::isfinite(fence_margin) || fence_margin < 0.0) {
    throw std::invalid_argument("fence_margin = " + toText(fence_margin) + " must be a distance >= 0 (m)");
  }
  if (!(2.0 * fence_margin < std::min(fence.x_max - fence.x_min, fence.y_max - fence.y_min))) {
    throw std::invalid_argument("fence_margin = " + toText(fence_margin) + " leaves nothing of the tank '" +
                                toText(fence) + "' (the margin is kept from every wall)");
  }
}

RunGuard::RunGuard(const RunGuardConfig& config)
    : config_(config), clearance_(std::numeric_limits<double>::infinity()) {
  config_.validate();
}

bool RunGuard::enter(RunState state, std::string message) {
  if (state == state_) return false;
  state_ = state;
  message_ = std::move(message);
  said_behind_ = false;
  return true;
}

bool RunGuard::poseAge(double age) {
  if (!config_.fenced || pose_lost_ || !(age > config_.pose_timeout)) return false;
  pose_lost_ = true;
  message_ = "geofence: no pose on fish/odom for " + (std::isfinite(age) ? cm(age) + " s" : std::string("ever")) +
             " (more than " + toText(config_.pose_timeout) + " s): stopped at the safe pose until one comes";
  return true;
}

void RunGuard::restart() {
  state_ = RunState::kFollowing;
  message_ = "a new route: following it";
  wall_.clear();
}

bool RunGuard::update(const Eigen::Vector2d& nose, double heading, bool route_done, const Eigen::Vector2d& target) {
  if (!nose.allFinite() || !target.allFinite()) return false;
  const Eigen::Vector2d to = target - nose;
  distance_ = to.norm();
  bearing_ = std::isfinite(heading) ? std::abs(std::remainder(std::atan2(to.y(), to.x()) - heading, 2.0 * M_PI)) : M_PI;
  if (config_.fenced) clearance_ = config_.fence.clearance(nose);
  const bool pose_back = pose_lost_;
  pose_lost_ = false;
  if (decide(nose, route_done, target)) return true;
  if (!pose_back) return false;
  message_ = "geofence: a pose again on fish/odom at " + point(nose);
  return true;
}

bool RunGuard::decide(const Eigen::Vector2d& nose, bool route_done, const Eigen::Vector2d& target) {
  if (state_ == RunState::kFenced) return false;  // latched until restart()
  if (config_.fenced && clearance_ < config_.fence_margin) {
    wall_ = config_.fence.nearestWall(nose);
    return enter(RunState::kFenced, "geofence: the nose at " + point(nose) + " is " + cm(clearance_) + " m from the wall " +
                                        wall_ + " (" + wallLine(config_.fence, wall_) + ") of the tank '" +
                                        toText(config_.fence) + "', margin " + toText(config_.fence_margin) +
                                        " m: stopped at the safe pose until a new route");
  }
  if (!route_done) return false;
  const std::string here = "the nose at " + point(nose) + ", " + cm(distance_) + " m from the last waypoint " + point(target);
  switch (config_.on_done) {
    case OnDone::kStop:
      return enter(RunState::kStopped, "on_done stop: " + here + ": the servos to the safe pose, the fish glides to rest");
    case OnDone::kContinue:
      return enter(RunState::kContinuing, "on_done continue: " + here + ": swimming on");
    case OnDone::kHold: break;
  }
  const double r = config_.hold_radius;
  const std::string deg = toText(std::round(bearing_ * 180.0 / M_PI)) + " deg";
  switch (state_) {
    case RunState::kFollowing:
      return enter(RunState::kHolding, "on_done hold: " + here + ": stopped while within " + toText(r) + " m of it");
    case RunState::kHolding:
      if (distance_ <= r) return false;
      if (bearing_ <= kAheadStart) {
        return enter(RunState::kReturning, "hold: " + here + ", out of the hold radius " + toText(r) + " m, " + deg +
                                               " off the heading: swimming back");
      }
      if (said_behind_) return false;
      said_behind_ = true;
      message_ = "hold: " + here + ", out of the hold radius " + toText(r) + " m but " + deg +
                 " off the heading (the controller swims forwards): stays stopped";
      return true;
    case RunState::kReturning:
      if (distance_ <= 0.5 * r) return enter(RunState::kHolding, "hold: " + here + ": back within half the hold radius: stopped");
      if (bearing_ > kAheadKeep) {
        return enter(RunState::kHolding, "hold: " + here + ", " + deg + " off the heading (passed or abeam): stopped");
      }
      return false;
    default:
      return false;
  }
}

}  // namespace asc_fish

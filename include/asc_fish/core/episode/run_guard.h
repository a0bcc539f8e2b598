#pragma once
// RunGuard: what a run does with the fish besides following its route: after the last waypoint
// (on_done) and near a wall (the geofence). fish_goal runs it on each nose position, after the
// WaypointFollower; stopped() is what it publishes on fish/estop (servo_mux and servo_driver take
// the servos to the safe pose at the rated speed, and the fish glides to rest).
// - on_done stop: stopped once the route is done, until restart().
// - on_done hold: station-keeping at the last waypoint. Stopped while the nose is within
//   hold_radius of it. Farther, the servos are released and the trained controller swims back to
//   the waypoint (still the target in force), but only while the waypoint is ahead: the trained
//   controllers swim forwards and steer by tens of degrees, none turns round. It starts when the
//   waypoint is within kAheadStart of the heading, and stops again (stopped, gliding) when the nose
//   is within half the radius (the glide then has the other half) or the waypoint is more than
//   kAheadKeep off the heading (passed, or abeam). A fish that glided past the waypoint (its
//   heading away from it) stays stopped: hold is then a stop.
// - on_done continue: nothing (the fish swims on past the last waypoint).
// - the geofence (a TankWalls and a margin): the moment the nose is less than the margin from a
//   wall, stopped and latched, whatever else is going on, until restart(); the message names the
//   wall. A fish whose nose is still within the margin after restart() is stopped again at once.
// - with a fence, no pose for pose_timeout (the tracker stopped, or has not started): stopped until
//   the next pose, which is then judged as any other (the fence's latch stays).
// restart() is a new route (fish/path) or the simulator's reset (time going back).
#include <Eigen/Core>
#include <string>

#include "asc_fish/core/episode/tank_walls.h"

namespace asc_fish {

enum class OnDone { kStop, kHold, kContinue };
// "stop" | "hold" | "continue"; std::invalid_argument naming `what` and the text otherwise.
OnDone parseOnDone(const std::string& text, const std::string& what = "on_done");
const char* toString(OnDone on_done);

struct RunGuardConfig {
  OnDone on_done = OnDone::kStop;
  double hold_radius = 0.3;  // m, on_done hold
  bool fenced = false;       // the geofence: `fence` with `fence_margin` (m) to each wall
  TankWalls fence;
  double fence_margin = 0.6;  // the fish glides on 0.5 m in the 10 s after a stop at 0.3 m/s
  double pose_timeout = 1.0;  // s, with a fence
  // std::invalid_argument naming hold_radius (finite, > 0), fence_margin (finite, >= 0, with the
  // rectangle then not empty), pose_timeout (finite, > 0) or tank (TankWalls::validate).
  void validate() const;
};

enum class RunState { kFollowing, kStopped, kHolding, kReturning, kContinuing, kFenced };
const char* toString(RunState state);

class RunGuard {
 public:
  // Hold swims back when the waypoint is within kAheadStart of the heading, and goes on while it
  // is within kAheadKeep (rad): a margin, so that a bearing near the edge does not stop-start.
  static constexpr double kAheadStart = 1.0471975511965976;  // 60 deg
  static constexpr double kAheadKeep = 1.5707963267948966;   // 90 deg

  explicit RunGuard(const RunGuardConfig& config);  // validates it
  // One nose position and heading (rad, world frame); route_done and target: the follower's done()
  // and current() (the last waypoint once done). True when there is something new to say
  // (message()): the state changed, or hold found the waypoint behind. A non-finite nose changes
  // nothing; a non-finite heading counts as the waypoint not ahead.
  bool update(const Eigen::Vector2d& nose, double heading, bool route_done, const Eigen::Vector2d& target);
  // How long ago the last pose came (s; +inf before the first). With a fence, older than
  // pose_timeout: stopped until update() gets the next one. True when that is new (message()).
  bool poseAge(double age);
  // A new route or a reset: following again, a stop (the fence's too) cleared.
  void restart();

  RunState state() const { return state_; }
  // The servos belong at the safe pose (fish/estop true).
  bool stopped() const {
    return pose_lost_ || state_ == RunState::kStopped || state_ == RunState::kHolding || state_ == RunState::kFenced;
  }
  bool poseLost() const { return pose_lost_; }
  const std::string& message() const { return message_; }
  // The wall of the fence stop ("x_min", "x_max", "y_min", "y_max"); empty otherwise.
  const std::string& wall() const { return wall_; }
  // At the last update: the nose's distance to the nearest wall (m; +inf without a fence), to the
  // target in force, and the target's bearing from the heading (rad, in [0, pi]).
  double clearance() const { return clearance_; }
  double distance() const { return distance_; }
  double bearing() const { return bearing_; }
  const RunGuardConfig& config() const { return config_; }

 private:
  // The fence and the route's end on a finite nose; true when the state changed.
  bool decide(const Eigen::Vector2d& nose, bool route_done, const Eigen::Vector2d& target);
  bool enter(RunState state, std::string message);

  RunGuardConfig config_;
  RunState state_ = RunState::kFollowing;
  std::string message_, wall_;
  double clearance_, distance_ = 0.0, bearing_ = 0.0;
  bool said_behind_ = false;  // hold: "the waypoint is behind" said since the last stop
  bool pose_lost_ = false;
};

}  // namespace asc_fish

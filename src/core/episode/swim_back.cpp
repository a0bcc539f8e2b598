#include "asc_fish/core/episode/swim_back.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "asc_fish/core/learning/compensator_observation.h"
#include "asc_fish/core/util/format.h"

namespace asc_fish {
namespace {

// a - b in (-pi, pi].
double angleBetween(double a, double b) { return std::remainder(a - b, 2.0 * M_PI); }

// The head's yaw swings with the tail beat (2-4.5 s here); its mean over about one is the heading.
constexpr double kHeadingTau = 0.5;  // s
// A fish this close to facing away from the start heading may turn either way: it turns the way the
// turning point was planned for (the side a turn moves the fish mirrors with its direction, and a
// fish coming back from the targets faces the start heading's opposite within noise).
constexpr double kTurnEither = 1.2;  // rad
// What the swim back learns of this fish, after one more measurement: the first replaces the
// configured guess (a trained gait's turn can move the fish 0.9 m to one side, where the guess is
// 0), later ones are averaged in with the estimate.
double learnt(double estimate, int samples_before, double measured) {
  return samples_before == 0 ? measured : 0.5 * estimate + 0.5 * measured;
}

constexpr double kLookahead = 0.8;   // m: the approach's carrot, ahead of the fish along the start's line
// A fish that stopped behind its turning point (a wall stopped it, or it coasted past) turns from
// there when it is within this of the point across the start's line: its approach then has farther
// to go, which the closed-loop stretch steers. Swimming back to a point behind it drove it into the
// wall again and again (a fish near the back wall of the rehearsal tank asked for the operator).
constexpr double kTurnReach = 0.5;  // m

// The gait with `delta` added to every offset, kept inside the CPG's bounds.
CpgParams withOffsets(const CpgParams& gait, double delta) {
  CpgVector v = gait.toVector();
  for (int j = 0; j < kNumJoints; ++j) {
    const int i = kNumCpgParams - kNumJoints + j;  // the offsets come last
    v(i) = std::clamp(v(i) + delta, CpgParams::lowerBounds()(i), CpgParams::upperBounds()(i));
  }
  return CpgParams::fromVector(v);
}

}  // namespace

SwimBackConfig SwimBackConfig::forStartTolerance(double start_tolerance) {
  SwimBackConfig c;
  c.position_tolerance = std::max(0.5 * start_tolerance, start_tolerance - 0.02);
  return c;
}

void SwimBackConfig::validate() const {
  const auto positive = [](double v, const char* name) {
    if (!std::isfinite(v) || v <= 0.0) throw std::invalid_argument(format("swim back: %s = %g must be > 0", name, v));
  };
  positive(position_tolerance, "position_tolerance");
  positive(heading_tolerance, "heading_tolerance");
  positive(speed_tolerance, "speed_tolerance");
  positive(rest_window, "rest_window");
  positive(turn_speed, "turn_speed");
  positive(turn_offset, "turn_offset");
  if (!std::isfinite(turn_amplitude) || turn_amplitude <= 0.0 || turn_amplitude > 1.0) {
    throw std::invalid_argument(format("swim back: turn_amplitude = %g must be in (0, 1]", turn_amplitude));
  }
  positive(heading_gain, "heading_gain");
  positive(offset_limit, "offset_limit");
  positive(update_period, "update_period");
  positive(glide_time, "glide_time");
  if (!std::isfinite(exit_travel) || exit_travel < 0.0 || exit_travel > 3.0) {
    throw std::invalid_argument(format("swim back: exit_travel = %g must be in [0, 3] m", exit_travel));
  }
  if (!std::isfinite(coast_angle) || std::abs(coast_angle) > 1.0) {
    throw std::invalid_argument(format("swim back: coast_angle = %g must be in [-1, 1] rad", coast_angle));
  }
  positive(attempt_timeout, "attempt_timeout");
  if (!std::isfinite(wall_margin) || wall_margin < 0.0) {
    throw std::invalid_argument(format("swim back: wall_margin = %g must be >= 0", wall_margin));
  }
  const double bound = CpgParams::upperBounds()(kNumCpgParams - 1);
  if (turn_offset > bound) throw std::invalid_argument(format("swim back: turn_offset = %g is beyond the CPG's offsets (%g)", turn_offset, bound));
  if (offset_limit > bound) throw std::invalid_argument(format("swim back: offset_limit = %g is beyond the CPG's offsets (%g)", offset_limit, bound));
  if (max_failures < 1) throw std::invalid_argument(format("swim back: max_failures = %d must be >= 1", max_failures));
}

const char* toString(SwimBackMode mode) {
  switch (mode) {
    case SwimBackMode::kSwim: return "swim";
    case SwimBackMode::kGlide: return "glide";
    case SwimBackMode::kReady: return "ready";
    case SwimBackMode::kOperator: return "operator";
  }
  return "?";
}

SwimBack::SwimBack(const SwimBackConfig& config, const CpgParams& gait, const Pose2D& start,
                   const std::optional<TankWalls>& walls)
    : config_(config), gait_(gait), start_(start), walls_(walls), glide_time_(config.glide_time), approach_glide_(config.glide_time),
      turns_{TurnModel{config.coast_angle, config.exit_travel, 0.0, 0}, TurnModel{config.coast_angle, config.exit_travel, 0.0, 0}} {
  u_ = Eigen::Vector2d(std::cos(start.yaw), std::sin(start.yaw));
  config_.validate();
  gait_.validate();
  if (walls_) {
    walls_->validate();
    if (!walls_->contains(Eigen::Vector2d(start.x, start.y), config_.wall_margin)) {
      throw std::invalid_argument(format("swim back: the start (%.2f, %.2f) is not inside the tank %s with %.2f m",
                                         start.x, start.y, toText(*walls_).c_str(), config_.wall_margin));
    }
  }
  begin(0.0);
}

void SwimBack::begin(double now) {
  mode_ = SwimBackMode::kSwim;
  stage_ = Stage::kToStart;
  turn_sign_ = 0.0;
  attempt_start_ = now;
  next_update_ = -1e300;
  failures_ = 0;
  window_.clear();
  have_heading_ = false;
  last_ = SwimBackCommand{};
}

void SwimBack::setGait(const CpgParams& gait) {
  gait.validate();
  gait_ = gait;
}

Eigen::Vector2d SwimBack::inside(const Eigen::Vector2d& p) const {
  if (!walls_) return p;
  const double m = config_.wall_margin;
  return Eigen::Vector2d(std::clamp(p.x(), walls_->x_min + m, walls_->x_max - m),
                         std::clamp(p.y(), walls_->y_min + m, walls_->y_max - m));
}

Eigen::Vector2d SwimBack::windowVelocity(double span) const {
  if (window_.size() < 2) return Eigen::Vector2d::Zero();
  const auto& newest = window_.back();
  auto it = window_.begin();
  while (std::next(it) != window_.end() && newest.first - std::next(it)->first >= span) ++it;
  const double dt = newest.first - it->first;
  return dt > 0.0 ? Eigen::Vector2d((newest.second - it->second) / dt) : Eigen::Vector2d::Zero();
}

double SwimBack::restSpeed() const {
  // Not known before a whole window of states: never at rest then.
  if (window_.size() < 2 || window_.back().first - window_.front().first < 0.9 * config_.rest_window) return 1e300;
  return windowVelocity(config_.rest_window).norm();
}

bool SwimBack::atStart(const FishState& s) const {
  const double off = std::hypot(s.pose.x - start_.x, s.pose.y - start_.y);
  return restSpeed() < config_.speed_tolerance && off <= config_.position_tolerance &&
         std::abs(angleBetween(s.pose.yaw, start_.yaw)) <= config_.heading_tolerance;
}

CpgParams SwimBack::steer(const FishState& s, const Eigen::Vector2d& carrot, double limit) const {
  Pose2D pose = s.pose;
  pose.yaw = heading_;
  const double e = headingError(pose, carrot);
  const double turn = std::clamp(config_.heading_gain * e, -limit, limit);
  return withOffsets(gait_, -turn);
}

SwimBackCommand SwimBack::fail(const std::string& why, double now, Stage next) {
  ++failures_;
  SwimBackCommand c;
  c.changed = true;
  c.note = format("swim back attempt %d of %d failed: ", failures_, config_.max_failures) + why;
  if (failures_ >= config_.max_failures) {
    mode_ = SwimBackMode::kOperator;
    c.mode = mode_;
    c.note += ": the operator is needed";
    last_ = c;
    return c;
  }
  mode_ = SwimBackMode::kSwim;
  stage_ = next;
  turn_sign_ = 0.0;
  attempt_start_ = now;
  next_update_ = -1e300;
  c.mode = mode_;
  c.params = gait_;
  last_ = c;
  return c;
}

SwimBackCommand SwimBack::update(const FishState& s) {
  const double now = s.time;
  if (!std::isfinite(now) || !std::isfinite(s.pose.x) || !std::isfinite(s.pose.y) || !std::isfinite(s.pose.yaw)) {
    throw std::invalid_argument("swim back: the fish's state is not finite");
  }
  const Eigen::Vector2d p(s.pose.x, s.pose.y);
  window_.emplace_back(now, p);
  while (window_.size() > 2 && now - window_[1].first >= config_.rest_window) window_.pop_front();
  if (!have_heading_) {
    heading_ = s.pose.yaw;
    have_heading_ = true;
  } else {
    const double a = 1.0 - std::exp(-std::max(0.0, now - heading_time_) / kHeadingTau);
    heading_ += a * angleBetween(s.pose.yaw, heading_);
  }
  heading_time_ = now;

  SwimBackCommand c = last_;
  c.changed = false;
  c.note.clear();
  if (mode_ == SwimBackMode::kReady || mode_ == SwimBackMode::kOperator) return c;
  if (now - attempt_start_ > config_.attempt_timeout) {
    return fail(format("not at the start after %.0f s (attempt_timeout): at (%.2f, %.2f)", config_.attempt_timeout,
                       p.x(), p.y()),
                now, Stage::kToStart);
  }
  if (now < next_update_) return c;
  next_update_ = now + config_.update_period;

  const Eigen::Vector2d s0(start_.x, start_.y);
  const double dist = (p - s0).norm();
  // Where the turn should begin: the fish leaves a spin swimming, and coasts this far along the start heading.
  const Eigen::Vector2d n(-u_.y(), u_.x());
  const TurnModel& plan = turn(turn_plan_);
  const Eigen::Vector2d g = inside(s0 - plan.exit_travel * u_ - turn_plan_ * plan.exit_side * n);
  const double to_g = (p - g).norm();
  const double heading_err = angleBetween(start_.yaw, heading_);  // left positive
  const Eigen::Vector2d v = windowVelocity(1.0);
  const auto glide = [&](Stage next, const std::string& why) {
    stage_ = next;
    mode_ = SwimBackMode::kGlide;
    stage_along_ = p;
    stage_speed_ = v.norm();
    stage_heading_ = heading_;
    c = SwimBackCommand{};
    c.mode = mode_;
    c.params = gait_;  // the CPG settles on the gait while the servos are held: the next episode starts from it
    c.changed = true;
    c.note = why;
    last_ = c;
    return c;
  };
  const auto swim = [&](const CpgParams& params, const Eigen::Vector2d& target, const std::string& why) {
    c.mode = mode_ = SwimBackMode::kSwim;
    c.params = params;
    c.target = target;
    c.changed = last_.mode != mode_ || !why.empty() ||
                (params.toVector() - last_.params.toVector()).cwiseAbs().maxCoeff() > 1e-4;
    c.note = why;
    last_ = c;
    return c;
  };

  // The last stretch, closed loop: the gait steered onto the start's line (a carrot kLookahead ahead
  // of the fish along it), gliding once the glide from the speed along the line ends at the start.
  const auto approach = [&](const std::string& why) {
    const double along = (p - s0).dot(u_);
    const double v_along = std::max(v.dot(u_), 0.0);
    if (-along <= approach_glide_ * v_along) {
      const SwimBackCommand gliding = glide(Stage::kSettle, format("gliding to the start from (%.2f, %.2f) at %.3f m/s%s%s",
                                                                     p.x(), p.y(), v_along, why.empty() ? "" : "; ", why.c_str()));
      approach_speed_ = v_along;
      return gliding;
    }
    const Eigen::Vector2d carrot = s0 + (along + kLookahead) * u_;
    return swim(steer(s, carrot, config_.offset_limit), carrot, why);
  };
  switch (stage_) {
    case Stage::kToStart: {
      // Already there at the leg's start (the operator's first placement): rest and check. Not after a
      // failed attempt: a fish that came to rest just outside the tolerance drifts on along its heading.
      if (failures_ == 0 && dist <= config_.position_tolerance && std::abs(heading_err) <= config_.heading_tolerance) {
        return glide(Stage::kSettle, format("at (%.2f, %.2f), within the start tolerances: coming to rest", p.x(), p.y()));
      }
      // Close enough that a glide from this speed ends at the start: coast.
      if (to_g <= std::max(glide_time_ * v.norm(), 0.25 * config_.position_tolerance)) {
        return glide(Stage::kStopping, format("gliding from (%.2f, %.2f) at %.3f m/s, %.2f m from the turning point (%.2f, %.2f)",
                                              p.x(), p.y(), v.norm(), to_g, g.x(), g.y()));
      }
      return swim(steer(s, g, config_.offset_limit), g, "");
    }
    case Stage::kStopping: {
      if (restSpeed() >= config_.turn_speed) return c;
      // Learn how far this fish coasts from a speed: the next glide starts where it ends at the start.
      if (stage_speed_ > 0.03) {
        const double measured = std::clamp((p - stage_along_).norm() / stage_speed_, 0.3, 30.0);
        glide_time_ = learnt(glide_time_, glide_samples_++, measured);
      }
      const bool behind = (p - g).dot(u_) < 0.0 && std::abs((p - g).dot(n)) <= kTurnReach;
      if (to_g > 2.0 * config_.position_tolerance && !behind) {
        return fail(format("stopped at (%.2f, %.2f), %.2f m from the turning point (%.2f, %.2f)", p.x(), p.y(), to_g,
                           g.x(), g.y()),
                    now, Stage::kToStart);
      }
      if (std::abs(heading_err) <= std::max(std::abs(plan.coast_angle), 0.5 * config_.heading_tolerance)) {
        stage_ = Stage::kApproach;
        return approach("facing the start heading: swimming to the start");
      }
      [[fallthrough]];
    }
    case Stage::kTurn: {
      // Turn on the spot; stop where the turn's coast (learnt) ends at the start heading.
      // The head turns back as the bent body straightens: the coast may be negative (turn past it).
      if (stage_ == Stage::kTurn && turn_sign_ * (turn_to_ - heading_) <= turn(turn_sign_).coast_angle) {
        stage_ = Stage::kApproach;
        return approach(format("turned to %.2f rad, %.2f rad from the start heading: swimming to the start", heading_,
                               heading_err));
      }
      const std::string why = stage_ == Stage::kTurn ? "" : format("turning on the spot at (%.2f, %.2f) by %.2f rad", p.x(), p.y(), heading_err);
      if (stage_ != Stage::kTurn) {  // the direction is chosen once per turn
        turn_from_ = p;
        turn_sign_ = std::abs(heading_err) > M_PI - kTurnEither ? turn_plan_ : (heading_err > 0.0 ? 1.0 : -1.0);
        turn_plan_ = turn_sign_;
        // The heading (unwrapped) at which this turn reaches the start heading: the long way round
        // when it turns against the error.
        turn_to_ = heading_ + heading_err + (turn_sign_ * heading_err < 0.0 ? turn_sign_ * 2.0 * M_PI : 0.0);
      }
      stage_ = Stage::kTurn;
      CpgParams spin = withOffsets(gait_, -turn_sign_ * config_.turn_offset);
      for (int j = 0; j < kNumJoints; ++j) spin.amplitude(j) *= config_.turn_amplitude;
      return swim(spin, s0, why);
    }
    case Stage::kApproach:
      return approach("");
    case Stage::kSettle: {
      if (restSpeed() >= config_.speed_tolerance) return c;
      if (approach_speed_ > 0.03) {
        // How far this fish glides from the approach's speed: the next approach glides where it ends.
        const double measured = std::clamp((p - stage_along_).dot(u_) / approach_speed_, 0.3, 30.0);
        approach_glide_ = learnt(approach_glide_, approach_samples_++, measured);
        approach_speed_ = 0.0;
      }
      if (turn_sign_ != 0.0) {
        const double coasted = turn_sign_ * angleBetween(heading_, stage_heading_);
        // One turn is one sample of all three. The coast is the heading's over the last glide (after
        // the approach's steering stopped); the travel and side from where the turn began to rest.
        TurnModel& m = turn(turn_sign_);
        m.coast_angle = learnt(m.coast_angle, m.samples, std::clamp(coasted, -1.0, 1.0));
        m.exit_travel = learnt(m.exit_travel, m.samples, std::clamp((p - turn_from_).dot(u_), 0.0, 3.0));
        m.exit_side = learnt(m.exit_side, m.samples, std::clamp(turn_sign_ * (p - turn_from_).dot(n), -1.0, 1.0));
        ++m.samples;
        // The other direction, never measured, is guessed the mirror of this one: nearer than the
        // configured guess for any gait, and its first measurement replaces it.
        TurnModel& other = turn(-turn_sign_);
        if (other.samples == 0) other = TurnModel{m.coast_angle, m.exit_travel, m.exit_side, 0};
        turn_sign_ = 0.0;
      }
      if (atStart(s)) {
        mode_ = SwimBackMode::kReady;
        c = SwimBackCommand{};
        c.mode = mode_;
        c.changed = true;
        c.note = format("at the start: (%.2f, %.2f) heading %.2f rad, %.2f m and %.2f rad off", p.x(), p.y(), s.pose.yaw,
                        dist, angleBetween(s.pose.yaw, start_.yaw));
        last_ = c;
        return c;
      }
      const bool placed = dist <= config_.position_tolerance;
      // Short of the start on its line and facing it: swim on; past it, or off its line: go round again.
      // Only well short and well on the line: a fish at rest beside the start, a few centimetres
      // short, glided again at once from where it was and failed there again.
      const double along = (p - s0).dot(u_), side = (p - s0).dot(n);
      const bool short_of_it = along < -0.5 * config_.position_tolerance && std::abs(side) <= 0.5 * config_.position_tolerance &&
                               std::abs(heading_err) <= config_.heading_tolerance;
      return fail(format("at rest at (%.2f, %.2f) heading %.2f rad: %.2f m and %.2f rad from the start", p.x(), p.y(),
                         s.pose.yaw, dist, angleBetween(s.pose.yaw, start_.yaw)),
                  now, short_of_it ? Stage::kApproach : placed ? Stage::kTurn : Stage::kToStart);
    }
  }
  return c;
}

TaskSpec framedTask(const TaskSpec& task, const Pose2D& actual) {
  TaskSpec framed = task;
  const double turn = actual.yaw - task.start.yaw;
  const Eigen::Rotation2D<double> r(turn);
  const Eigen::Vector2d from(task.start.x, task.start.y), to(actual.x, actual.y);
  for (Eigen::Vector2d& t : framed.targets) t = to + r * (t - from);
  framed.start = actual;
  return framed;
}

}  // namespace asc_fish

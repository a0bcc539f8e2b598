#pragma once
// SwimBack: what drives a real fish between two training episodes, so that it resets itself instead
// of an operator putting it back (docs/trainer.md, "On a real fish"). ROS-free: the trainer node
// feeds it the tracked states and does what each command says; the in-process runner
// (swim_back_rollout.h) does the same with a FishSim, so both are this one state machine.
//
// The leg:
//   1. kSwim towards the turning point: exit_travel behind the start on its heading, and to the side
//      as far as the last turn took the fish (the spin of 3 moves it, and it coasts on after it). The
//      trusted gait (the best verified CPG) is steered by a heading law on its offsets, the same on
//      every joint (a positive offset turns the fish clockwise: heading_feedback.h):
//      o_j = gait o_j - clamp(heading_gain * e, +-offset_limit), e the bearing of the turning point
//      less the heading (the head's yaw low-passed over half a tail beat).
//   2. kGlide (the trainer's estop: the servos at the safe pose) once a glide from the fish's speed
//      ends at the turning point; it coasts until slower than turn_speed. Stopped farther than
//      2 position_tolerance from it: the attempt failed, it swims again; unless it stopped behind
//      the point (a wall, a longer coast) within 0.5 m of it across the start's line: it turns there.
//   3. kSwim, turning: the gait at turn_amplitude of its amplitudes with every offset -+turn_offset
//      (a tight circle of a few tenths of a metre) towards the start heading, until the turn's coast
//      would end there. It turns the way the turning point was planned for (the last turn's) when
//      it faces within 1.2 rad of away from the start heading, the long way round if need be.
//   4. kSwim, the approach: the gait steered by the heading law onto the start's line (a carrot
//      0.8 m ahead of the fish along it), until a glide from its speed along the line ends at the
//      start; then kGlide to rest (speed below speed_tolerance over rest_window), the CPG settling
//      on the gait while the servos are held. kReady when within position_tolerance and
//      heading_tolerance of the start. Otherwise the attempt failed: short of the start by more than
//      half the tolerance, and within half of it of its line, it swims on; near it turns again, else
//      it goes round again; after max_failures failed
//      attempts, or attempt_timeout in one, kOperator (the operator is asked, named by the caller).
// How far the fish coasts is learnt from each glide (distance over the speed at its start, a time
// constant, from glide_time; the approach's glide apart), and for each direction of turn how far
// the heading turns on in the last glide (from coast_angle; the spin stops that much early), and
// how far from where the turn began the fish comes to rest along the start heading (from
// exit_travel) and to which side: the first measurement replaces the configured guess (and guesses the other direction, its
// mirror, until that is measured), later ones are averaged in.
// Commands change only every update_period (the node sets them with a service call, not every tick).
// The turning point is kept inside the tank's walls with wall_margin.
// Measured in process (swim_back_spread --tracker, docs/trainer.md "Resets on a real fish"): over 720
// returns of four controller and fish pairs seen through the tank's tracker, 669 of one attempt, at
// most 8, no operator call.
#include <Eigen/Core>

#include <deque>
#include <optional>
#include <string>
#include <utility>

#include "asc_fish/core/cpg/cpg_params.h"
#include "asc_fish/core/episode/tank_walls.h"
#include "asc_fish/core/sim/fish_types.h"

namespace asc_fish {

struct SwimBackConfig {
  double position_tolerance = 0.2;  // m: at rest this close to the start (the trainer's start_tolerance)
  double heading_tolerance = 0.3;   // rad: and heading this close to the start's
  double speed_tolerance = 0.03;    // m/s: at rest, the nose's mean speed over rest_window (a glide decays slowly: at 0.01 m/s it has drifted 0.3 m more)
  double rest_window = 1.0;         // s
  double turn_speed = 0.03;         // m/s: slow enough to turn on the spot alike each time (from 0.05, one
                                    // gait's turns ended spread 3 times as far across the start line)
  double turn_offset = 0.25;        // rad: the spin's offset (the CPG's offsets end at 0.27)
  double turn_amplitude = 0.5;      // the spin's amplitudes, as a fraction of the gait's (a slower exit)
  double coast_angle = -0.2;        // rad: how far a spin coasts once stopped, before one is measured (negative: the
                                    // head turns back as the bent body straightens)
  double exit_travel = 1.1;         // m: how far the fish goes along the start heading from where a turn begins, ditto
  double heading_gain = 0.3;        // rad of offset per rad of heading error
  double offset_limit = 0.15;        // rad
  double update_period = 0.2;       // s
  double glide_time = 3.0;          // s: glide distance / speed at its start, before one is measured
  double attempt_timeout = 150.0;   // s of swimming and gliding per attempt
  int max_failures = 8;             // attempts before the operator is asked
  double wall_margin = 0.3;         // m: carrots keep this far from the walls

  // Throws std::invalid_argument naming the field for a value out of range or not finite.
  void validate() const;
  // The trainer's: position_tolerance inside the episode's own start check (`start_tolerance`, m)
  // by the tracker's noise and a resting fish's drift. A return accepted at the edge was refused by
  // the next pose, and swum again.
  static SwimBackConfig forStartTolerance(double start_tolerance);
};

enum class SwimBackMode { kSwim, kGlide, kReady, kOperator };
const char* toString(SwimBackMode mode);

struct SwimBackCommand {
  SwimBackMode mode = SwimBackMode::kSwim;
  CpgParams params;               // the CPG's: kSwim the gait steering, kGlide the gait itself (held by the
                                  // estop, the CPG settles on it for the next episode)
  Eigen::Vector2d target = Eigen::Vector2d::Zero();  // kSwim: the carrot (published as fish/target)
  bool changed = false;           // the mode, the parameters or the carrot changed at this update
  std::string note;               // why the mode changed, when it did (a failure names itself)
};

class SwimBack {
 public:
  // Throws std::invalid_argument: config.validate(), an invalid gait (CpgParamError), a start that is
  // not inside the walls with the margin.
  SwimBack(const SwimBackConfig& config, const CpgParams& gait, const Pose2D& start,
           const std::optional<TankWalls>& walls = std::nullopt);

  // A new return leg from `now` (s, the states' clock): attempts and failures start over.
  void begin(double now);
  // The gait to swim with from the next leg on (the trainer's best verified CPG changes); what was
  // learnt of the coasting is kept. Throws CpgParamError for an invalid one.
  void setGait(const CpgParams& gait);
  // The command for the tracked state `s` at s.time (non-decreasing). A non-finite state throws
  // std::invalid_argument (the caller holds the fish instead: a tracker that lost it).
  SwimBackCommand update(const FishState& s);

  // At rest (over the last rest_window of states given to update) within the start tolerances.
  bool atStart(const FishState& s) const;
  // The nose's speed over the last rest_window of states (m/s): the tracker's velocity is too noisy
  // to tell rest (a few cm/s), its positions are not.
  double restSpeed() const;
  SwimBackMode mode() const { return mode_; }
  int failures() const { return failures_; }
  int attempts() const { return failures_ + 1; }
  double glideTime() const { return glide_time_; }
  double coastAngle() const { return turns_[turn_plan_ > 0.0 ? 1 : 0].coast_angle; }  // of the planned turn
  const Pose2D& start() const { return start_; }
  const SwimBackConfig& config() const { return config_; }

 private:
  enum class Stage { kToStart, kStopping, kTurn, kApproach, kSettle };
  Eigen::Vector2d inside(const Eigen::Vector2d& p) const;  // kept off the walls
  CpgParams steer(const FishState& s, const Eigen::Vector2d& carrot, double limit) const;
  SwimBackCommand fail(const std::string& why, double now, Stage next);
  // The nose's mean velocity over the newest `span` seconds of states.
  Eigen::Vector2d windowVelocity(double span) const;

  SwimBackConfig config_;
  CpgParams gait_;
  Pose2D start_;
  std::optional<TankWalls> walls_;
  SwimBackMode mode_ = SwimBackMode::kSwim;
  Stage stage_ = Stage::kToStart;
  double attempt_start_ = 0.0;
  double next_update_ = -1e300;
  int failures_ = 0;
  // What is learnt of a turn, one for each direction (a trained gait's offsets make them differ):
  // how far the heading turns on in the last glide (rad, towards the turn), how far from where the
  // turn began the fish comes to rest along the start heading (m), and to which side (m: towards
  // the turn's direction, to the left of the start heading after a left turn).
  struct TurnModel {
    double coast_angle, exit_travel, exit_side;
    int samples;  // turns measured
  };
  TurnModel& turn(double sign) { return turns_[sign > 0.0 ? 1 : 0]; }
  const TurnModel& turn(double sign) const { return turns_[sign > 0.0 ? 1 : 0]; }
  double glide_time_;
  double approach_glide_ = 0.0;  // s: the approach's glide distance over its speed (learnt as glide_time_)
  int glide_samples_ = 0, approach_samples_ = 0;
  double approach_speed_ = 0.0;  // m/s along the line as the current approach glide began (0: none)
  TurnModel turns_[2];     // right (clockwise), left
  double turn_plan_ = 1.0;  // the direction the turning point is planned for (+1 left): the last turn's
  Eigen::Vector2d u_;  // the start heading
  // Where the current glide started, how fast, and the heading then; the current spin's direction.
  Eigen::Vector2d stage_along_ = Eigen::Vector2d::Zero();
  double stage_speed_ = 0.0, stage_heading_ = 0.0, turn_sign_ = 0.0, turn_to_ = 0.0;
  Eigen::Vector2d turn_from_ = Eigen::Vector2d::Zero();  // where the current turn began
  SwimBackCommand last_;
  std::deque<std::pair<double, Eigen::Vector2d>> window_;  // (time, nose) over rest_window
  double heading_ = 0.0, heading_time_ = 0.0;  // the yaw low-passed over a tail beat (unwrapped)
  bool have_heading_ = false;
};

// The task's start moved to `actual` and every target moved rigidly with it (rotated by
// actual.yaw - task.start.yaw about the start, then translated): the same task relative to the fish,
// so candidates that start a little apart are scored on the same route.
TaskSpec framedTask(const TaskSpec& task, const Pose2D& actual);

}  // namespace asc_fish

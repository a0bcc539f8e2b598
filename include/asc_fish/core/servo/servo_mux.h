#pragma once
// ServoMux: what reaches the servos. It sums the global (CPG) command and the local compensation,
// a_t = u_g + u_l, and guards the result: compensation clamped to +-K_l whatever sent it, joints
// clamped to their limits and moved no faster than the servos' rated speed, watchdogs on both inputs,
// an e-stop, and malformed inputs refused and counted. Pure logic: time is always an argument.
//
// Watchdogs, evaluated at every update(now):
//  - a compensation is used only while |now - stamp| <= compensation_timeout, otherwise it counts as
//    zero (the CPG alone drives the fish);
//  - a CPG command is used only while |now - stamp| <= cpg_timeout; otherwise the output goes to the
//    safe pose at the rated speed (or holds where it is, if cpg_timeout_action is kHold);
//  - the window is symmetric so that a command stamped far in the future cannot stay fresh forever.
// The e-stop overrides everything: the output goes to the safe pose and stays there until released.
//
// Steps: no output moves more than max_speed * min(dt, max_dt, period) from the previous one
// (dt = time since the previous tick), so each is within max_speed * period however late it comes.
// Own ticks: a tick normally follows each CPG command (update(stamp)). When the CPG falls silent the
// caller keeps ticking on its own (ownTick(now)) as ownTickDue(now) says: the first once the last
// tick is older than cpg_timeout, then one every period while the CPG stays lost, so the output
// ramps to the safe pose (or holds) one step per period and keeps coming; a fresh CPG command
// stops the own ticks, the first one stamped after the last own tick ticks (triggerTickDue), and
// the ramp goes back up the same way. While the CPG is alive, time between ticks is never longer than cpg_timeout, so a
// caller whose clock stands still between ticks (lockstep simulation) never gets an own tick.
//
// The stamp rule, for a caller with a clock of its own (the node: ROS time, sim time from /clock in
// simulation), which passes it to submit(..., clock) and observeClock(clock):
//  - a command stamped more than max_stamp_lead ahead of the clock, or more than max_stamp_lag
//    behind it, is refused (stamp_ahead / stamp_behind): a zero stamp, a stamp from another clock;
//  - a command stamped before the one held from its source is refused (out_of_order): the held one
//    is newer, and a CPG stamp behind the last tick would tick back in time;
//  - a CPG command ticks only at or after the last tick (triggerTickDue), so ticks never go back;
//  - time going back is told by the clock, never by a message: a clock earlier than the last one
//    seen (a simulator restarted, /clock replayed) is a clock jump, counted, and starts over as
//    restart_on_clock_jump says; a junk stamp cannot fake one.
// Without a clock (the in-process Rollout, tests) only the stamp's own checks apply and a tick
// earlier than the last is the clock jump.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "asc_fish/core/sim/fish_types.h"
#include "asc_fish/core/servo/joint_command_parser.h"
#include "asc_fish/core/servo/rate_limiter.h"

namespace asc_fish {

struct ServoMuxConfig {
  enum class TimeoutAction { kSafePose, kHold };

  JointLimits limits;
  double compensation_limit = 0.03;  // K_l, rad (the paper's 0.01..0.03); 0 disables compensation
  double cpg_timeout = 0.1;          // s
  double compensation_timeout = 0.1; // s
  JointVector safe_pose = JointVector::Zero();  // rad, inside the limits
  TimeoutAction cpg_timeout_action = TimeoutAction::kSafePose;
  // s, the control period (the servo_mux node's 1 / rate; config/sim.yaml's control_period): the
  // largest step is max_speed * period, and own ticks come once per period.
  double period = 0.02;
  // When time goes backwards (a simulation reset), start over as if just constructed: inputs
  // dropped, output at the safe pose, no rate limit on that jump. Off: keep the output and treat the
  // tick as dt = 0 (what a real fish wants if its clock is ever stepped back).
  bool restart_on_clock_jump = false;
  // s, how far a command's stamp may be from the caller's clock (the stamp rule above). Ahead: the
  // clock (/clock) can reach the mux after a command computed from the same tick, by a few periods
  // at most. Behind: the command's age on arrival (latency; at a simulator's time_scale, its multiple).
  double max_stamp_lead = 0.25;
  double max_stamp_lag = 1.0;

  // Empty when usable, else what is wrong (names the field and the value).
  std::string validate() const;
};

enum class InputSource { kCpg = 0, kCompensation = 1 };

enum class MuxMode {
  kNormal,    // CPG + compensation
  kCpgOnly,   // no fresh compensation
  kSafePose,  // no fresh CPG command: going to / holding the safe pose
  kHold,      // no fresh CPG command, cpg_timeout_action = kHold
  kEstop,     // e-stop engaged: safe pose until released
};
const char* muxModeName(MuxMode mode);

struct MuxCounters {
  // rejects[source][reason]
  std::array<std::array<std::uint64_t, kNumRejectReasons>, 2> rejects{};
  std::array<std::uint64_t, 2> accepted{};
  std::uint64_t cpg_timeouts = 0;           // fresh -> stale transitions of the CPG input
  std::uint64_t compensation_timeouts = 0;  // fresh -> stale transitions of the compensation
  std::uint64_t ticks = 0;
  std::uint64_t bad_ticks = 0;    // update() with a non-finite time: output held
  std::uint64_t clock_jumps = 0;  // the clock going back (observeClock), or update() earlier than the last
  std::uint64_t own_ticks = 0;    // ownTick() calls with a finite time

  std::uint64_t totalRejects(InputSource source) const;
};

struct MuxOutput {
  JointVector position = JointVector::Zero();  // rad, always finite and inside the limits
  MuxMode mode = MuxMode::kSafePose;
};

class ServoMux {
 public:
  // Throws std::invalid_argument when config.validate() is not empty.
  explicit ServoMux(const ServoMuxConfig& config);

  // Each returns nullopt when the input is accepted (it replaces the previous one of its source),
  // else the reason it was refused (counted; the previous input stays).
  std::optional<RejectReason> submitCpg(const std::vector<std::string>& names,
                                        const std::vector<double>& positions, double stamp);
  std::optional<RejectReason> submitCompensation(const std::vector<std::string>& names,
                                                 const std::vector<double>& positions, double stamp);
  // In process (Rollout, the swim back): the four joints in jointNames() order.
  std::optional<RejectReason> submitCpg(const JointVector& positions, double stamp);
  std::optional<RejectReason> submitCompensation(const JointVector& positions, double stamp);
  std::optional<RejectReason> submit(InputSource source, const std::vector<std::string>& names,
                                     const std::vector<double>& positions, double stamp);
  // The same, judged by the stamp rule (top of this file) against `clock` (s; not finite: the clock
  // is not known yet, e.g. no /clock received, and only the order is checked). Observes the clock.
  std::optional<RejectReason> submit(InputSource source, const std::vector<std::string>& names,
                                     const std::vector<double>& positions, double stamp, double clock);
  // The stamp rule's checks against the clock alone (bad, ahead, behind), without submitting.
  std::optional<RejectReason> checkStampAgainstClock(double stamp, double clock) const;
  // Tells the mux its clock (s); earlier than the last seen is a clock jump: counted, and with
  // restart_on_clock_jump a restart at the safe pose, else the output kept (inputs and tick history
  // dropped: they belong to the old time line). Not finite: ignored.
  void observeClock(double clock);
  void setEstop(bool engaged) { estop_ = engaged; }
  bool estop() const { return estop_; }

  // One control tick at time `now` (s), triggered by a CPG command: the command to send.
  MuxOutput update(double now);

  // Own ticks, while the CPG is silent (see the top of this file). ownTickDue: the CPG command is
  // stale at `now`, and the last tick is older than cpg_timeout, or the last tick was an own tick
  // that found the CPG lost and is at least half a period old (the caller's timer runs at the
  // period; half absorbs its jitter). Never before the first tick. ownTick: one tick at `now`, as
  // update(), that keeps the ticking on its own while the CPG command is stale.
  bool ownTickDue(double now) const;
  MuxOutput ownTick(double now);
  // False for a CPG command stamped before the last tick (ticking at its stamp would step back in
  // time), or at it when that was an own tick (computed before the mux ticked on its own; it is
  // submitted all the same, stops the own ticks (fresh), and the CPG's next command ticks). At the
  // last CPG tick's own stamp it is true: a lockstep resend, answered again (dt = 0).
  bool triggerTickDue(double stamp) const;
  // Whether a CPG command that submit() answered with `reason` ticks at its stamp: one refused for
  // its payload does (a lockstep simulator must not stall on a bad message), one refused for its
  // stamp does not, and either only as triggerTickDue(stamp) says.
  bool cpgTickDue(const std::optional<RejectReason>& reason, double stamp) const;
  bool ownTicking() const { return own_ticking_; }

  // True when the compensation held is stamped exactly `stamp` (the tick it was computed for).
  bool hasCompensationFor(double stamp) const;
  // Drops the inputs and the tick history; output continues from `position` (clamped into limits).
  void reset(const JointVector& position);

  const MuxCounters& counters() const { return counters_; }
  const ServoMuxConfig& config() const { return config_; }
  const JointVector& position() const { return limiter_.position(); }
  MuxMode mode() const { return mode_; }

 private:
  struct Input {
    bool valid = false;
    JointVector value = JointVector::Zero();
    double stamp = 0.0;
    bool was_fresh = false;
  };
  bool fresh(Input& input, double now, double timeout, std::uint64_t* timeouts);
  MuxOutput tick(double now, bool own);

  ServoMuxConfig config_;
  RateLimiter limiter_;
  std::array<Input, 2> inputs_;
  bool estop_ = false;
  bool has_last_tick_ = false;
  double last_tick_ = 0.0;
  bool last_tick_own_ = false;
  bool own_ticking_ = false;  // the last tick was an own tick that found the CPG command stale
  MuxMode mode_ = MuxMode::kSafePose;
  bool has_clock_ = false;
  double clock_ = 0.0;  // the latest clock observed (observeClock)
  MuxCounters counters_;
};

}  // namespace asc_fish

#include "asc_fish/ros/servo_mux_node.h"

#include "asc_fish/ros/episode_marker.h"
#include "asc_fish/ros/servo_param_reader.h"
#include <limits>
#include <stdexcept>

namespace asc_fish {

bool readServoMuxNodeParams(const ros::NodeHandle& pnh, ServoMuxNodeParams* params,
                            std::string* error) {
  ServoParamReader r(pnh);
  ServoMuxNodeParams p;
  const std::string trigger = r.text("trigger", "cpg", {"cpg", "timer"});
  p.trigger = trigger == "timer" ? ServoMuxNodeParams::Trigger::kTimer : ServoMuxNodeParams::Trigger::kCpg;
  p.rate = r.number("rate", p.rate, 0.0, 1000.0, true);
  p.wait_for_compensation = r.flag("wait_for_compensation", p.wait_for_compensation);
  p.compensation_wait = r.number("compensation_wait", p.compensation_wait, 0.0, 1.0, true);
  p.diagnostics_period = r.number("diagnostics_period", p.diagnostics_period, 0.0, 60.0, true);
  p.start_estopped = r.flag("start_estopped", p.start_estopped);

  ServoMuxConfig& m = p.mux;
  m.limits = readJointLimits(r);
  m.compensation_limit = r.number("compensation_limit", m.compensation_limit, 0.0, kJointLimit);
  m.cpg_timeout = r.number("cpg_timeout", m.cpg_timeout, 0.0, 10.0, true);
  m.compensation_timeout = r.number("compensation_timeout", m.compensation_timeout, 0.0, 10.0, true);
  m.safe_pose = r.joints("safe_pose", m.safe_pose, -kJointLimit, kJointLimit);
  const std::string action = r.text("cpg_timeout_action", "safe_pose", {"safe_pose", "hold"});
  m.cpg_timeout_action = action == "hold" ? ServoMuxConfig::TimeoutAction::kHold
                                          : ServoMuxConfig::TimeoutAction::kSafePose;
  m.restart_on_clock_jump = r.flag("restart_on_clock_jump", m.restart_on_clock_jump);
  m.max_stamp_lead = r.number("max_stamp_lead", m.max_stamp_lead, 0.0, 3600.0, true);
  m.max_stamp_lag = r.number("max_stamp_lag", m.max_stamp_lag, 0.0, 3600.0, true);
  m.period = 1.0 / p.rate;
  if (r.ok()) {
    const std::string err = m.validate();
    if (!err.empty()) r.fail("parameters of " + pnh.getNamespace() + ": " + err);
  }
  if (!r.ok()) {
    *error = r.error();
    return false;
  }
  *params = p;
  return true;
}

ServoMuxNode::ServoMuxNode(const ros::NodeHandle& nh, const ros::NodeHandle& pnh) : nh_(nh), pnh_(pnh) { init(); }

void ServoMuxNode::init() {
  std::string error;
  if (!readServoMuxNodeParams(pnh_, &params_, &error)) throw std::invalid_argument(error);
  mux_ = std::make_unique<ServoMux>(params_.mux);
  if (params_.start_estopped) {
    // A fish in the water is not driven before whoever drives it (the trainer) says so: roslaunch
    // starts the controllers in any order, and the CPG runs before the trainer's hold arrives.
    mux_->setEstop(true);
    ROS_WARN("servo_mux: start_estopped: the safe pose until fish/estop is released");
  }
  out_.name.assign(jointNames().begin(), jointNames().end());
  out_.position.assign(kNumJoints, 0.0);

  cmd_pub_ = nh_.advertise<JointCommand>("fish/servo_command", 10);
  diag_pub_ = nh_.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);
  // No Nagle: a command that waits for the next TCP segment is a late command.
  const auto hints = ros::TransportHints().tcpNoDelay();
  cpg_sub_ = nh_.subscribe("fish/cpg_command", 10, &ServoMuxNode::onCpg, this, hints);
  comp_sub_ = nh_.subscribe("fish/compensation", 10, &ServoMuxNode::onCompensation, this, hints);
  estop_sub_ = nh_.subscribe("fish/estop", 10, &ServoMuxNode::onEstop, this, hints);

  if (params_.trigger == ServoMuxNodeParams::Trigger::kTimer) {
    timer_ = nh_.createTimer(ros::Duration(1.0 / params_.rate), &ServoMuxNode::onTimer, this);
  } else {
    // Wall clock: it must run when ROS time does not come from the CPG's ticks; it ticks only when
    // the core says ROS time went on without them (ServoMux::ownTickDue).
    watchdog_timer_ = nh_.createWallTimer(ros::WallDuration(params_.mux.period), &ServoMuxNode::onWatchdog, this);
    wait_timer_ = nh_.createWallTimer(ros::WallDuration(params_.compensation_wait),
                                      &ServoMuxNode::onWaitExpired, this, true, false);
  }
  diag_timer_ = nh_.createWallTimer(ros::WallDuration(params_.diagnostics_period),
                                    &ServoMuxNode::onDiagnostics, this);
  ROS_INFO("servo_mux: trigger %s, K_l %.3f rad, timeouts cpg %.3f s / compensation %.3f s%s",
           params_.trigger == ServoMuxNodeParams::Trigger::kTimer ? "timer" : "cpg",
           params_.mux.compensation_limit, params_.mux.cpg_timeout, params_.mux.compensation_timeout,
           params_.wait_for_compensation ? ", waiting for the same-tick compensation" : "");
}

void ServoMuxNode::warnReject(const char* topic, RejectReason reason, double stamp, double clock) {
  // Wall-clock throttle: sim time may be what stands still.
  const ros::WallTime now = ros::WallTime::now();
  if ((now - last_reject_warn_).toSec() < 1.0) return;
  last_reject_warn_ = now;
  ROS_WARN("servo_mux: rejected a message on %s (%s: stamp %.3f s, clock %.3f s; counted on /diagnostics)",
           topic, rejectReasonName(reason), stamp, clock);
}

double ServoMuxNode::clock() {
  // ROS time is zero until the first /clock under sim time: not known yet.
  const ros::Time now = ros::Time::now();
  return now.isZero() ? std::numeric_limits<double>::quiet_NaN() : now.toSec();
}

void ServoMuxNode::onCpg(const JointCommand::ConstPtr& msg) {
  const double stamp = msg->header.stamp.toSec();
  const double now = clock();
  mux_->observeClock(now);  // a clock jump first: it starts the mux over before this command counts
  // Sim time is monotonic over a simulator reset, so the reset comes as a marked CPG command
  // (episode_marker.h): start over at the safe pose before taking it, as Rollout::run() does. Only
  // for a stamp near the clock: a junk command cannot restart the mux.
  if (params_.mux.restart_on_clock_jump && isEpisodeStart(msg->header) &&
      !mux_->checkStampAgainstClock(stamp, now)) {
    flushPending();  // the old episode's last tick goes out first (a lockstep simulator ignores it)
    mux_->reset(params_.mux.safe_pose);
    ++episode_restarts_;
    ROS_INFO_THROTTLE(1.0, "servo_mux: episode start at %.3f s: restarted at the safe pose", stamp);
  }
  const auto reason = mux_->submit(InputSource::kCpg, msg->name, msg->position, stamp, now);
  if (reason) warnReject("fish/cpg_command", *reason, stamp, now);
  if (params_.trigger != ServoMuxNodeParams::Trigger::kCpg) return;
  // A command refused for its payload still ticks (from the last good command, or the safe pose once
  // that is stale), one refused for its stamp does not, and none behind the last tick
  // (ServoMux::cpgTickDue): the next CPG command, or own tick, takes it.
  if (!mux_->cpgTickDue(reason, stamp)) return;
  flushPending();
  if (!params_.wait_for_compensation || mux_->hasCompensationFor(stamp)) {
    tick(msg->header.stamp);
    return;
  }
  pending_ = msg->header.stamp;
  wait_timer_.stop();
  wait_timer_.start();
}

void ServoMuxNode::onCompensation(const JointCommand::ConstPtr& msg) {
  const double stamp = msg->header.stamp.toSec();
  const double now = clock();
  const auto reason = mux_->submit(InputSource::kCompensation, msg->name, msg->position, stamp, now);
  if (reason) {
    warnReject("fish/compensation", *reason, stamp, now);
    return;
  }
  if (pending_ && msg->header.stamp == *pending_) {
    wait_timer_.stop();
    const ros::Time stamp = *pending_;
    pending_.reset();
    tick(stamp);
  }
}

void ServoMuxNode::onEstop(const std_msgs::Bool::ConstPtr& msg) {
  if (msg->data != mux_->estop()) {
    if (msg->data) {
      ROS_ERROR("servo_mux: e-stop engaged: going to the safe pose until released");
    } else {
      ROS_WARN("servo_mux: e-stop released");
    }
  }
  mux_->setEstop(msg->data);
}

void ServoMuxNode::flushPending() {
  if (!pending_) return;
  wait_timer_.stop();
  ++wait_expired_;
  const ros::Time stamp = *pending_;
  pending_.reset();
  tick(stamp);
}

void ServoMuxNode::onWaitExpired(const ros::WallTimerEvent&) {
  if (!pending_) return;
  ROS_WARN_THROTTLE(1.0, "servo_mux: no compensation for tick %.3f within %.3f s: CPG alone",
                    pending_->toSec(), params_.compensation_wait);
  flushPending();
}

void ServoMuxNode::onTimer(const ros::TimerEvent&) {
  mux_->observeClock(clock());
  tick(ros::Time::now());
}

void ServoMuxNode::onWatchdog(const ros::WallTimerEvent&) {
  // The core never asks for an own tick before the first tick (before the CPG ever spoke there is
  // nothing to guard, and a lockstep simulator would take such a command as its tick's) nor while
  // CPG commands keep ROS time within cpg_timeout of the last tick (ServoMux::ownTickDue).
  if (pending_) return;
  const ros::Time now = ros::Time::now();
  mux_->observeClock(clock());  // /clock gone back with the CPG silent: start over all the same
  if (!mux_->ownTickDue(now.toSec())) return;
  tick(now, true);
}

void ServoMuxNode::tick(const ros::Time& stamp, bool own) {
  const MuxOutput out = own ? mux_->ownTick(stamp.toSec()) : mux_->update(stamp.toSec());
  if (out.mode != last_mode_) {
    if (out.mode == MuxMode::kSafePose || out.mode == MuxMode::kHold) {
      ROS_WARN("servo_mux: no fresh CPG command: %s", muxModeName(out.mode));
    } else {
      ROS_INFO("servo_mux: mode %s", muxModeName(out.mode));
    }
    last_mode_ = out.mode;
  }
  out_.header.stamp = stamp;
  for (int j = 0; j < kNumJoints; ++j) out_.position[j] = out.position[j];
  cmd_pub_.publish(out_);
}

void ServoMuxNode::onDiagnostics(const ros::WallTimerEvent&) {
  const MuxCounters& c = mux_->counters();
  diagnostic_msgs::DiagnosticArray arr;
  arr.header.stamp = ros::Time::now();
  diagnostic_msgs::DiagnosticStatus st;
  st.name = ros::this_node::getName();
  st.hardware_id = "fish";
  const MuxMode mode = mux_->mode();
  st.level = mode == MuxMode::kEstop ? diagnostic_msgs::DiagnosticStatus::ERROR
             : (mode == MuxMode::kSafePose || mode == MuxMode::kHold)
                 ? diagnostic_msgs::DiagnosticStatus::WARN
                 : diagnostic_msgs::DiagnosticStatus::OK;
  st.message = muxModeName(mode);
  const auto add = [&st](const std::string& k, const std::string& v) {
    diagnostic_msgs::KeyValue kv;
    kv.key = k;
    kv.value = v;
    st.values.push_back(kv);
  };
  add("mode", muxModeName(mode));
  add("estop", mux_->estop() ? "true" : "false");
  add("ticks", std::to_string(c.ticks));
  add("accepted_cpg", std::to_string(c.accepted[0]));
  add("accepted_compensation", std::to_string(c.accepted[1]));
  for (int r = 0; r < kNumRejectReasons; ++r) {
    const std::string reason = rejectReasonName(static_cast<RejectReason>(r));
    add("rejected_cpg_" + reason, std::to_string(c.rejects[0][r]));
    add("rejected_compensation_" + reason, std::to_string(c.rejects[1][r]));
  }
  add("rejected_cpg", std::to_string(c.totalRejects(InputSource::kCpg)));
  add("rejected_compensation", std::to_string(c.totalRejects(InputSource::kCompensation)));
  add("cpg_timeouts", std::to_string(c.cpg_timeouts));
  add("compensation_timeouts", std::to_string(c.compensation_timeouts));
  add("compensation_wait_expired", std::to_string(wait_expired_));
  add("watchdog_ticks", std::to_string(c.own_ticks));
  add("clock_jumps", std::to_string(c.clock_jumps));
  add("episode_restarts", std::to_string(episode_restarts_));
  add("bad_ticks", std::to_string(c.bad_ticks));
  arr.status.push_back(st);
  diag_pub_.publish(arr);
}

}  // namespace asc_fish

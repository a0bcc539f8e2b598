#include "asc_fish/ros/servo_driver_node.h"

#include <algorithm>
#include <cmath>

#include "asc_fish/core/servo/maestro_protocol.h"
#include "asc_fish/ros/servo_param_reader.h"
#include <stdexcept>

namespace asc_fish {

bool readServoDriverParams(const ros::NodeHandle& pnh, ServoDriverParams* params, std::string* error) {
  ServoParamReader r(pnh);
  ServoDriverParams p;
  p.port = r.text("port", p.port);
  p.baud = r.integer("baud", p.baud, 1200, 250000);
  p.rate = r.number("rate", p.rate, 0.0, 500.0, true);
  p.reply_timeout = r.number("reply_timeout", p.reply_timeout, 0.001, 1.0);
  p.reconnect_min = r.number("reconnect_min", p.reconnect_min, 0.01, 60.0);
  p.reconnect_max = r.number("reconnect_max", p.reconnect_max, 0.01, 600.0);
  if (r.ok() && p.reconnect_max < p.reconnect_min) {
    r.fail("parameter " + pnh.resolveName("reconnect_max") + " = " + std::to_string(p.reconnect_max) +
           ": must be >= reconnect_min (" + std::to_string(p.reconnect_min) + ")");
  }
  p.board_speed_limit = r.flag("board_speed_limit", p.board_speed_limit);
  p.board_acceleration = r.integer("board_acceleration", p.board_acceleration, 0, 255);
  p.errors_period = r.number("errors_period", p.errors_period, 0.0, 60.0, true);
  p.diagnostics_period = r.number("diagnostics_period", p.diagnostics_period, 0.0, 60.0, true);

  ServoMuxConfig& g = p.guard;
  g.limits = readJointLimits(r);
  g.compensation_limit = 0.0;  // the driver has no compensation input
  g.period = 1.0 / p.rate;     // it ticks on its own timer: one step per tick at the rated speed
  g.cpg_timeout = r.number("command_timeout", 0.2, 0.0, 10.0, true);
  g.safe_pose = r.joints("safe_pose", g.safe_pose, -kJointLimit, kJointLimit);
  const std::string action = r.text("timeout_action", "safe_pose", {"safe_pose", "hold"});
  g.cpg_timeout_action = action == "hold" ? ServoMuxConfig::TimeoutAction::kHold
                                          : ServoMuxConfig::TimeoutAction::kSafePose;
  if (r.ok()) {
    const std::string err = g.validate();
    if (!err.empty()) r.fail("parameters of " + pnh.getNamespace() + ": " + err);
  }

  const ServoChannelCalibration d;
  const std::vector<int> channels = r.integers("channels", {0, 1, 2, 3}, 0, maestro::kMaxChannel);
  const std::vector<int> direction = r.integers("direction", {1, 1, 1, 1}, -1, 1);
  const JointVector centre = r.joints("centre_us", JointVector::Constant(d.centre_us), 1.0, 4095.0);
  const JointVector per_rad = r.joints("us_per_rad", JointVector::Constant(d.us_per_rad), 1.0, 1e5);
  const JointVector min_us = r.joints("min_us", JointVector::Constant(d.min_us), 1.0, 4095.0);
  const JointVector max_us = r.joints("max_us", JointVector::Constant(d.max_us), 1.0, 4095.0);
  for (int j = 0; j < kNumJoints; ++j) {
    auto& c = p.calibration[j];
    c.channel = channels[j];
    c.direction = direction[j];
    c.centre_us = centre[j];
    c.us_per_rad = per_rad[j];
    c.min_us = min_us[j];
    c.max_us = max_us[j];
  }
  if (r.ok()) {
    const std::string err = ServoCalibration::validate(p.calibration);
    if (!err.empty()) {
      r.fail("calibration parameters (channels, centre_us, us_per_rad, direction, min_us, max_us) of " +
             pnh.getNamespace() + ": " + err);
    }
  }
  if (!r.ok()) {
    *error = r.error();
    return false;
  }
  *params = p;
  return true;
}

ServoDriverNode::ServoDriverNode(const ros::NodeHandle& nh, const ros::NodeHandle& pnh) : nh_(nh), pnh_(pnh) {
  init();
}

void ServoDriverNode::init() {
  std::string error;
  if (!readServoDriverParams(pnh_, &params_, &error)) throw std::invalid_argument(error);
  guard_ = std::make_unique<ServoMux>(params_.guard);
  calibration_ = std::make_unique<ServoCalibration>(params_.calibration);
  state_.name.assign(jointNames().begin(), jointNames().end());

  state_pub_ = nh_.advertise<sensor_msgs::JointState>("fish/joint_states", 10);
  diag_pub_ = nh_.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);
  const auto hints = ros::TransportHints().tcpNoDelay();
  cmd_sub_ = nh_.subscribe("fish/servo_command", 10, &ServoDriverNode::onCommand, this, hints);
  estop_sub_ = nh_.subscribe("fish/estop", 10, &ServoDriverNode::onEstop, this, hints);
  next_connect_ = ros::SteadyTime::now();
  next_errors_ = ros::SteadyTime::now();
  backoff_ = params_.reconnect_min;
  // On sim time (the rehearsal tank, faster than real time) the board is driven at `rate` of sim
  // time, so the fish gets its commands at the control rate whatever the time scale.
  if (ros::Time::isSimTime()) {
    sim_tick_timer_ = nh_.createTimer(ros::Duration(1.0 / params_.rate), &ServoDriverNode::onSimTick, this);
  } else {
    tick_timer_ = nh_.createSteadyTimer(ros::WallDuration(1.0 / params_.rate), &ServoDriverNode::onTick, this);
  }
  diag_timer_ = nh_.createWallTimer(ros::WallDuration(params_.diagnostics_period),
                                    &ServoDriverNode::onDiagnostics, this);
  ROS_INFO("servo_driver: Maestro on %s at %d baud, %.0f Hz, command timeout %.2f s -> %s",
           params_.port.c_str(), params_.baud, params_.rate, params_.guard.cpg_timeout,
           params_.guard.cpg_timeout_action == ServoMuxConfig::TimeoutAction::kHold ? "hold" : "safe pose");
}

ServoDriverNode::~ServoDriverNode() {
  if (port_.isOpen()) park();
}

void ServoDriverNode::park() {
  maestro::Bytes out;
  for (int j = 0; j < kNumJoints; ++j) {
    const auto& c = calibration_->channel(j);
    const auto s = maestro::setSpeed(c.channel, maestro::speedForRate(params_.guard.limits.max_speed[j], c.us_per_rad));
    out.insert(out.end(), s.begin(), s.end());
  }
  for (int j = 0; j < kNumJoints; ++j) {
    const auto t = maestro::setTarget(calibration_->channel(j).channel,
                                      calibration_->toTarget(j, params_.guard.safe_pose[j]));
    out.insert(out.end(), t.begin(), t.end());
  }
  std::string error;
  if (port_.write(out, replyTimeout(), &error)) {
    ROS_INFO("servo_driver: shutting down: the board takes the servos to the safe pose at the rated speed");
  } else {
    ROS_ERROR("servo_driver: shutting down: could not park the servos: %s", error.c_str());
  }
}

std::chrono::milliseconds ServoDriverNode::replyTimeout() const {
  return std::chrono::milliseconds(std::max<long>(1, std::lround(params_.reply_timeout * 1000.0)));
}

void ServoDriverNode::onCommand(const JointCommand::ConstPtr& msg) {
  const auto reason = guard_->submitCpg(msg->name, msg->position, msg->header.stamp.toSec());
  if (reason) {
    ROS_WARN_THROTTLE(1.0, "servo_driver: rejected a message on fish/servo_command (%s)",
                      rejectReasonName(*reason));
  }
}

void ServoDriverNode::onEstop(const std_msgs::Bool::ConstPtr& msg) {
  if (msg->data && !guard_->estop()) ROS_ERROR("servo_driver: e-stop engaged: going to the safe pose");
  if (!msg->data && guard_->estop()) ROS_WARN("servo_driver: e-stop released");
  guard_->setEstop(msg->data);
}

bool ServoDriverNode::readPositions(JointVector* q, bool* plausible, std::string* error) {
  maestro::Bytes query;
  for (int j = 0; j < kNumJoints; ++j) {
    const auto b = maestro::getPosition(calibration_->channel(j).channel);
    query.insert(query.end(), b.begin(), b.end());
  }
  std::vector<std::uint8_t> reply;
  if (!port_.write(query, replyTimeout(), error)) return false;
  if (!port_.read(kNumJoints * maestro::kReplyBytes, replyTimeout(), &reply, error)) return false;
  *plausible = true;
  for (int j = 0; j < kNumJoints; ++j) {
    const std::uint16_t v = maestro::decodeReply(reply[2 * j], reply[2 * j + 1]);
    *plausible = *plausible && calibration_->plausible(j, v);
    (*q)[j] = calibration_->toAngle(j, v);
  }
  return true;
}

bool ServoDriverNode::connect(std::string* error) {
  if (!port_.open(params_.port, params_.baud, error)) return false;
  // Get Errors first: it clears the register, so what is read later is new.
  std::vector<std::uint8_t> reply;
  if (!port_.write(maestro::getErrors(), replyTimeout(), error) ||
      !port_.read(maestro::kReplyBytes, replyTimeout(), &reply, error)) {
    port_.close();
    return false;
  }
  board_errors_ |= maestro::decodeReply(reply[0], reply[1]);
  maestro::Bytes setup;
  for (int j = 0; j < kNumJoints; ++j) {
    const auto& c = calibration_->channel(j);
    const auto speed = params_.board_speed_limit
                           ? maestro::speedForRate(params_.guard.limits.max_speed[j], c.us_per_rad)
                           : std::uint16_t{0};
    const auto s = maestro::setSpeed(c.channel, speed);
    const auto a = maestro::setAcceleration(c.channel, static_cast<std::uint16_t>(params_.board_acceleration));
    setup.insert(setup.end(), s.begin(), s.end());
    setup.insert(setup.end(), a.begin(), a.end());
  }
  if (!port_.write(setup, replyTimeout(), error)) {
    port_.close();
    return false;
  }
  // Start the rate limit where the servos are, when the board knows (0 = not driven yet).
  JointVector q;
  bool plausible = false;
  if (!readPositions(&q, &plausible, error)) {
    port_.close();
    return false;
  }
  if (plausible) guard_->reset(q);
  last_q_.reset();
  return true;
}

void ServoDriverNode::disconnect(const std::string& why) {
  port_.close();
  ++disconnects_;
  last_error_ = why;
  last_q_.reset();
  next_connect_ = ros::SteadyTime::now() + ros::WallDuration(backoff_);
  ROS_ERROR_THROTTLE(5.0, "servo_driver: %s: %s; reopening in %.2f s", params_.port.c_str(), why.c_str(),
                     backoff_);
  backoff_ = std::min(2.0 * backoff_, params_.reconnect_max);
}

bool ServoDriverNode::exchange(const ros::Time& now, std::string* error) {
  const MuxOutput out = guard_->update(now.toSec());
  maestro::Bytes targets;
  for (int j = 0; j < kNumJoints; ++j) {
    const auto b = maestro::setTarget(calibration_->channel(j).channel,
                                      calibration_->toTarget(j, out.position[j]));
    targets.insert(targets.end(), b.begin(), b.end());
  }
  if (!port_.write(targets, replyTimeout(), error)) return false;

  JointVector q;
  bool plausible = false;
  if (!readPositions(&q, &plausible, error)) return false;
  if (!plausible) {
    // A servo the board does not drive has no angle to report; publishing one would lie.
    ROS_WARN_THROTTLE(5.0, "servo_driver: board reports positions outside the calibrated pulse range");
    return true;
  }
  state_.header.stamp = now;
  state_.position.assign(q.data(), q.data() + kNumJoints);
  state_.velocity.clear();
  if (last_q_ && now > last_q_stamp_) {
    const JointVector dq = (q - *last_q_) / (now - last_q_stamp_).toSec();
    state_.velocity.assign(dq.data(), dq.data() + kNumJoints);
  }
  last_q_ = q;
  last_q_stamp_ = now;
  state_pub_.publish(state_);

  if (ros::SteadyTime::now() >= next_errors_) {
    next_errors_ = ros::SteadyTime::now() + ros::WallDuration(params_.errors_period);
    std::vector<std::uint8_t> reply;
    if (!port_.write(maestro::getErrors(), replyTimeout(), error) ||
        !port_.read(maestro::kReplyBytes, replyTimeout(), &reply, error)) {
      return false;
    }
    const std::uint16_t e = maestro::decodeReply(reply[0], reply[1]);
    board_errors_ |= e;
    if (e) ROS_WARN_THROTTLE(5.0, "servo_driver: board reports errors: %s", maestro::describeErrors(e).c_str());
  }
  return true;
}

void ServoDriverNode::onSimTick(const ros::TimerEvent&) {
  // Sim time moves in the simulator's steps: a timer that fell behind fires again at the same
  // instant, and a second exchange then would publish a state of the same stamp.
  const ros::Time now = ros::Time::now();
  if (now <= last_sim_tick_) return;
  last_sim_tick_ = now;
  onTick(ros::SteadyTimerEvent{});
}

void ServoDriverNode::onTick(const ros::SteadyTimerEvent&) {
  ++ticks_;
  std::string error;
  if (!port_.isOpen()) {
    if (ros::SteadyTime::now() < next_connect_) return;
    if (!connect(&error)) {
      disconnect(error);
      return;
    }
    ++connects_;
    backoff_ = params_.reconnect_min;
    ROS_INFO("servo_driver: connected to %s", params_.port.c_str());
  }
  if (!exchange(ros::Time::now(), &error)) {
    ++io_errors_;
    disconnect(error);
  }
}

void ServoDriverNode::onDiagnostics(const ros::WallTimerEvent&) {
  diagnostic_msgs::DiagnosticArray arr;
  arr.header.stamp = ros::Time::now();
  diagnostic_msgs::DiagnosticStatus st;
  st.name = ros::this_node::getName();
  st.hardware_id = params_.port;
  const bool connected = port_.isOpen();
  const MuxMode mode = guard_->mode();
  st.level = !connected || mode == MuxMode::kEstop ? diagnostic_msgs::DiagnosticStatus::ERROR
             : (mode == MuxMode::kSafePose || mode == MuxMode::kHold || board_errors_)
                 ? diagnostic_msgs::DiagnosticStatus::WARN
                 : diagnostic_msgs::DiagnosticStatus::OK;
  st.message = connected ? std::string("connected, ") + muxModeName(mode) : "disconnected: " + last_error_;
  const auto add = [&st](const std::string& k, const std::string& v) {
    diagnostic_msgs::KeyValue kv;
    kv.key = k;
    kv.value = v;
    st.values.push_back(kv);
  };
  const MuxCounters& c = guard_->counters();
  add("connected", connected ? "true" : "false");
  add("mode", muxModeName(mode));
  add("connects", std::to_string(connects_));
  add("disconnects", std::to_string(disconnects_));
  add("io_errors", std::to_string(io_errors_));
  add("last_error", last_error_);
  add("board_errors", maestro::describeErrors(board_errors_));
  add("accepted_commands", std::to_string(c.accepted[0]));
  add("rejected_commands", std::to_string(c.totalRejects(InputSource::kCpg)));
  add("command_timeouts", std::to_string(c.cpg_timeouts));
  arr.status.push_back(st);
  diag_pub_.publish(arr);
}

}  // namespace asc_fish

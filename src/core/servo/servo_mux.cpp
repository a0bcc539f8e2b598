#include "asc_fish/core/servo/servo_mux.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace asc_fish {

std::string ServoMuxConfig::validate() const {
  const std::string limits_error = limits.validate();
  if (!limits_error.empty()) return limits_error;
  std::ostringstream err;
  if (!std::isfinite(compensation_limit) || compensation_limit < 0.0) {
    err << "compensation_limit must be finite and >= 0 rad, got " << compensation_limit;
  } else if (!std::isfinite(cpg_timeout) || cpg_timeout <= 0.0) {
    err << "cpg_timeout must be finite and > 0 s, got " << cpg_timeout;
  } else if (!std::isfinite(compensation_timeout) || compensation_timeout <= 0.0) {
    err << "compensation_timeout must be finite and > 0 s, got " << compensation_timeout;
  } else if (!std::isfinite(period) || period <= 0.0) {
    err << "period must be finite and > 0 s, got " << period;
  } else if (!std::isfinite(max_stamp_lead) || max_stamp_lead <= 0.0) {
    err << "max_stamp_lead must be finite and > 0 s, got " << max_stamp_lead;
  } else if (!std::isfinite(max_stamp_lag) || max_stamp_lag <= 0.0) {
    err << "max_stamp_lag must be finite and > 0 s, got " << max_stamp_lag;
  } else {
    for (int j = 0; j < kNumJoints; ++j) {
      if (!std::isfinite(safe_pose[j]) || safe_pose[j] < limits.lower[j] ||
          safe_pose[j] > limits.upper[j]) {
        err << "safe_pose of " << jointNames()[j] << " must lie within [" << limits.lower[j] << ", "
            << limits.upper[j] << "], got " << safe_pose[j];
        break;
      }
    }
  }
  return err.str();
}

const char* muxModeName(MuxMode mode) {
  switch (mode) {
    case MuxMode::kNormal: return "normal";
    case MuxMode::kCpgOnly: return "cpg_only";
    case MuxMode::kSafePose: return "safe_pose";
    case MuxMode::kHold: return "hold";
    case MuxMode::kEstop: return "estop";
  }
  return "unknown";
}

std::uint64_t MuxCounters::totalRejects(InputSource source) const {
  std::uint64_t sum = 0;
  for (auto n : rejects[static_cast<int>(source)]) sum += n;
  return sum;
}

namespace {
const ServoMuxConfig& checked(const ServoMuxConfig& config) {
  const std::string err = config.validate();
  if (!err.empty()) throw std::invalid_argument("ServoMux: " + err);
  return config;
}
}  // namespace

ServoMux::ServoMux(const ServoMuxConfig& config)
    : config_(checked(config)), limiter_(config.limits) {
  limiter_.reset(config_.safe_pose);
}

std::optional<RejectReason> ServoMux::submit(InputSource source, const std::vector<std::string>& names,
                                             const std::vector<double>& positions, double stamp) {
  JointVector q;
  const auto reason = parseJointCommand(names, positions, stamp, &q);
  const int s = static_cast<int>(source);
  if (reason) {
    ++counters_.rejects[s][static_cast<int>(*reason)];
    return reason;
  }
  ++counters_.accepted[s];
  Input& in = inputs_[s];
  in.valid = true;
  in.value = q;
  in.stamp = stamp;
  return std::nullopt;
}

std::optional<RejectReason> ServoMux::checkStampAgainstClock(double stamp, double clock) const {
  if (!std::isfinite(stamp) || stamp < 0.0) return RejectReason::kBadStamp;
  if (std::isfinite(clock)) {
    if (stamp > clock + config_.max_stamp_lead) return RejectReason::kStampAhead;
    if (stamp < clock - config_.max_stamp_lag) return RejectReason::kStampBehind;
  }
  return std::nullopt;
}

void ServoMux::observeClock(double clock) {
  if (!std::isfinite(clock)) return;
  if (has_clock_ && clock < clock_) {
    ++counters_.clock_jumps;
    reset(config_.restart_on_clock_jump ? config_.safe_pose : limiter_.position());
  }
  has_clock_ = true;
  clock_ = clock;
}

std::optional<RejectReason> ServoMux::submit(InputSource source, const std::vector<std::string>& names,
                                             const std::vector<double>& positions, double stamp,
                                             double clock) {
  observeClock(clock);
  std::optional<RejectReason> reason = checkStampAgainstClock(stamp, clock);
  const Input& held = inputs_[static_cast<int>(source)];
  if (!reason && held.valid && stamp < held.stamp) reason = RejectReason::kOutOfOrder;
  if (reason) {
    ++counters_.rejects[static_cast<int>(source)][static_cast<int>(*reason)];
    return reason;
  }
  return submit(source, names, positions, stamp);
}

std::optional<RejectReason> ServoMux::submitCpg(const std::vector<std::string>& names,
                                                const std::vector<double>& positions, double stamp) {
  return submit(InputSource::kCpg, names, positions, stamp);
}

std::optional<RejectReason> ServoMux::submitCompensation(const std::vector<std::string>& names,
                                                         const std::vector<double>& positions,
                                                         double stamp) {
  return submit(InputSource::kCompensation, names, positions, stamp);
}

namespace {
const std::vector<std::string>& jointNameList() {
  static const std::vector<std::string> names(jointNames().begin(), jointNames().end());
  return names;
}
std::vector<double> toStd(const JointVector& v) { return std::vector<double>(v.data(), v.data() + kNumJoints); }
}  // namespace

std::optional<RejectReason> ServoMux::submitCpg(const JointVector& positions, double stamp) {
  return submitCpg(jointNameList(), toStd(positions), stamp);
}

std::optional<RejectReason> ServoMux::submitCompensation(const JointVector& positions, double stamp) {
  return submitCompensation(jointNameList(), toStd(positions), stamp);
}

bool ServoMux::hasCompensationFor(double stamp) const {
  const Input& c = inputs_[static_cast<int>(InputSource::kCompensation)];
  return c.valid && c.stamp == stamp;
}

bool ServoMux::fresh(Input& input, double now, double timeout, std::uint64_t* timeouts) {
  const bool is_fresh = input.valid && std::abs(now - input.stamp) <= timeout;
  if (input.was_fresh && !is_fresh) ++*timeouts;
  input.was_fresh = is_fresh;
  return is_fresh;
}

void ServoMux::reset(const JointVector& position) {
  limiter_.reset(position);
  inputs_ = {};
  has_last_tick_ = false;
  last_tick_ = 0.0;
  last_tick_own_ = false;
  own_ticking_ = false;
}

bool ServoMux::ownTickDue(double now) const {
  if (!has_last_tick_ || !std::isfinite(now)) return false;
  // A fresh CPG command that made no tick (stamped before the last own tick) is not a lost CPG:
  // its next command ticks, so the handback always goes through a CPG tick (and its compensation).
  const Input& cpg = inputs_[static_cast<int>(InputSource::kCpg)];
  if (cpg.valid && std::abs(now - cpg.stamp) <= config_.cpg_timeout) return false;
  const double since = now - last_tick_;
  return own_ticking_ ? since >= 0.5 * config_.period : since > config_.cpg_timeout;
}

bool ServoMux::triggerTickDue(double stamp) const {
  if (!has_last_tick_) return true;
  return last_tick_own_ ? stamp > last_tick_ : stamp >= last_tick_;
}

bool ServoMux::cpgTickDue(const std::optional<RejectReason>& reason, double stamp) const {
  return !(reason && isStampReject(*reason)) && triggerTickDue(stamp);
}

MuxOutput ServoMux::update(double now) { return tick(now, false); }

MuxOutput ServoMux::ownTick(double now) { return tick(now, true); }

MuxOutput ServoMux::tick(double now, bool own) {
  if (!std::isfinite(now)) {
    ++counters_.bad_ticks;
    return MuxOutput{limiter_.position(), mode_};
  }
  ++counters_.ticks;
  if (own) ++counters_.own_ticks;
  double dt = has_last_tick_ ? now - last_tick_ : 0.0;
  if (dt < 0.0) {
    ++counters_.clock_jumps;
    if (config_.restart_on_clock_jump) reset(config_.safe_pose);
    dt = 0.0;
  }
  has_last_tick_ = true;
  last_tick_ = now;

  Input& cpg = inputs_[static_cast<int>(InputSource::kCpg)];
  Input& comp = inputs_[static_cast<int>(InputSource::kCompensation)];
  // Both watchdogs run every tick, so their timeout counts do not depend on the e-stop.
  const bool cpg_fresh = fresh(cpg, now, config_.cpg_timeout, &counters_.cpg_timeouts);
  const bool comp_fresh =
      fresh(comp, now, config_.compensation_timeout, &counters_.compensation_timeouts);
  last_tick_own_ = own;
  own_ticking_ = own && !cpg_fresh;

  JointVector target;
  if (estop_) {
    mode_ = MuxMode::kEstop;
    target = config_.safe_pose;
  } else if (!cpg_fresh) {
    const bool hold = config_.cpg_timeout_action == ServoMuxConfig::TimeoutAction::kHold;
    mode_ = hold ? MuxMode::kHold : MuxMode::kSafePose;
    target = hold ? limiter_.position() : config_.safe_pose;
  } else if (comp_fresh) {
    mode_ = MuxMode::kNormal;
    const double k = config_.compensation_limit;
    target = cpg.value + comp.value.cwiseMax(-k).cwiseMin(k);
  } else {
    mode_ = MuxMode::kCpgOnly;
    target = cpg.value;
  }
  return MuxOutput{limiter_.step(target, std::min(dt, config_.period)), mode_};
}

}  // namespace asc_fish

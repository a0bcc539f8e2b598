#include "asc_fish/ros/servo_param_reader.h"

#include <cmath>
#include <sstream>

#include "asc_fish/ros/param_reader.h"

namespace asc_fish {

std::string ServoParamReader::describe(const std::string& name) const {
  XmlRpc::XmlRpcValue v;
  std::ostringstream s;
  s << pnh_.resolveName(name) << " = ";
  if (pnh_.getParam(name, v)) {
    s << v;
  } else {
    s << "(unset)";
  }
  return s.str();
}

void ServoParamReader::fail(const std::string& name, const std::string& why) {
  errors_.add(name, "parameter " + describe(name) + ": " + why);
}

bool ServoParamReader::refusedAsDouble(const std::string& name, bool list) {
  const std::string why = integerTypeProblem(pnh_, name, list);
  if (!why.empty()) errors_.add(name, "parameter " + pnh_.resolveName(name) + " " + why);
  return !why.empty();
}

void ServoParamReader::fail(const std::string& message) {
  errors_.add(message, message);
}

double ServoParamReader::number(const std::string& name, double def, double lo, double hi,
                                bool lo_open) {
  if (!pnh_.hasParam(name)) return def;
  double v = def;
  std::ostringstream range;
  range << "must be a number in " << (lo_open ? "(" : "[") << lo << ", " << hi << "]";
  if (!pnh_.getParam(name, v) || !std::isfinite(v) || v > hi || v < lo || (lo_open && v == lo)) {
    fail(name, range.str());
    return def;
  }
  return v;
}

int ServoParamReader::integer(const std::string& name, int def, int lo, int hi) {
  if (!pnh_.hasParam(name)) return def;
  if (refusedAsDouble(name, false)) return def;
  int v = def;
  if (!pnh_.getParam(name, v) || v < lo || v > hi) {
    fail(name, "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return def;
  }
  return v;
}

bool ServoParamReader::flag(const std::string& name, bool def) {
  if (!pnh_.hasParam(name)) return def;
  bool v = def;
  if (!pnh_.getParam(name, v)) {
    fail(name, "must be true or false");
    return def;
  }
  return v;
}

std::string ServoParamReader::text(const std::string& name, const std::string& def,
                                   const std::set<std::string>& allowed) {
  std::string v = def;
  if (pnh_.hasParam(name) && !pnh_.getParam(name, v)) {
    fail(name, "must be a string");
    return def;
  }
  if (v.empty()) {
    fail(name, "must not be empty");
  } else if (!allowed.empty() && !allowed.count(v)) {
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    fail(name, "must be one of " + list);
    return def;
  }
  return v;
}

JointVector ServoParamReader::joints(const std::string& name, const JointVector& def, double lo,
                                     double hi) {
  if (!pnh_.hasParam(name)) return def;
  std::vector<double> v;
  std::ostringstream why;
  why << "must be a list of " << kNumJoints << " numbers (joint1..joint4) in [" << lo << ", " << hi
      << "]";
  if (!pnh_.getParam(name, v) || v.size() != static_cast<size_t>(kNumJoints)) {
    fail(name, why.str());
    return def;
  }
  JointVector q;
  for (int j = 0; j < kNumJoints; ++j) {
    if (!std::isfinite(v[j]) || v[j] < lo || v[j] > hi) {
      fail(name, why.str());
      return def;
    }
    q[j] = v[j];
  }
  return q;
}

std::vector<int> ServoParamReader::integers(const std::string& name, const std::vector<int>& def,
                                            int lo, int hi) {
  if (!pnh_.hasParam(name) || refusedAsDouble(name, true)) return def;
  std::vector<int> v;
  const std::string why = "must be a list of " + std::to_string(def.size()) + " integers in [" +
                          std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (!pnh_.getParam(name, v) || v.size() != def.size()) {
    fail(name, why);
    return def;
  }
  for (int x : v) {
    if (x < lo || x > hi) {
      fail(name, why);
      return def;
    }
  }
  return v;
}

JointLimits readJointLimits(ServoParamReader& reader) {
  JointLimits l;
  l.lower = reader.joints("lower_limits", l.lower, -kJointLimit, kJointLimit);
  l.upper = reader.joints("upper_limits", l.upper, -kJointLimit, kJointLimit);
  l.max_speed = reader.joints("max_speed", l.max_speed, 1e-3, 100.0);
  l.max_dt = reader.number("max_dt", l.max_dt, 0.0, 1.0, true);
  if (reader.ok()) {
    const std::string err = l.validate();
    if (!err.empty()) reader.fail("parameters lower_limits/upper_limits: " + err);
  }
  return l;
}

}  // namespace asc_fish

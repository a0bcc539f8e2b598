#include "asc_fish/core/servo/servo_mux_config.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "asc_fish/core/util/yaml_file.h"

namespace asc_fish {
namespace {

[[noreturn]] void refuse(const std::string& origin, const std::string& key, const std::string& why) {
  throw std::invalid_argument(origin + ": key '" + key + "' " + why);
}

void readNumber(const YAML::Node& map, const std::string& key, const std::string& origin, double* out) {
  const YAML::Node v = map[key];
  if (!v) return;
  double d;
  try {
    d = v.as<double>();
  } catch (const YAML::Exception&) {
    refuse(origin, key, "is not a number");
  }
  if (!std::isfinite(d)) refuse(origin, key, "is not finite");
  *out = d;
}

void readJoints(const YAML::Node& map, const std::string& key, const std::string& origin, JointVector* out) {
  const YAML::Node v = map[key];
  if (!v) return;
  if (!v.IsSequence() || v.size() != static_cast<std::size_t>(kNumJoints)) {
    refuse(origin, key, "must be a list of " + std::to_string(kNumJoints) + " numbers");
  }
  JointVector q;
  for (int j = 0; j < kNumJoints; ++j) {
    try {
      q(j) = v[j].as<double>();
    } catch (const YAML::Exception&) {
      refuse(origin, key, "entry " + std::to_string(j) + " is not a number");
    }
    if (!std::isfinite(q(j))) refuse(origin, key, "entry " + std::to_string(j) + " is not finite");
  }
  *out = q;
}

}  // namespace

ServoMuxConfig servoMuxConfigFromYaml(const YAML::Node& node, const std::string& origin) {
  if (!node.IsMap()) throw std::invalid_argument(origin + ": must be a map of servo_mux parameters");
  ServoMuxConfig c;
  readNumber(node, "compensation_limit", origin, &c.compensation_limit);
  readNumber(node, "cpg_timeout", origin, &c.cpg_timeout);
  readNumber(node, "compensation_timeout", origin, &c.compensation_timeout);
  readNumber(node, "max_dt", origin, &c.limits.max_dt);
  readNumber(node, "max_stamp_lead", origin, &c.max_stamp_lead);
  readNumber(node, "max_stamp_lag", origin, &c.max_stamp_lag);
  double rate = 1.0 / c.period;
  readNumber(node, "rate", origin, &rate);
  if (!(rate > 0.0)) refuse(origin, "rate", "must be > 0 Hz");
  c.period = 1.0 / rate;
  readJoints(node, "safe_pose", origin, &c.safe_pose);
  readJoints(node, "lower_limits", origin, &c.limits.lower);
  readJoints(node, "upper_limits", origin, &c.limits.upper);
  readJoints(node, "max_speed", origin, &c.limits.max_speed);
  if (const YAML::Node a = node["cpg_timeout_action"]) {
    const std::string s = a.as<std::string>("");
    if (s == "safe_pose") {
      c.cpg_timeout_action = ServoMuxConfig::TimeoutAction::kSafePose;
    } else if (s == "hold") {
      c.cpg_timeout_action = ServoMuxConfig::TimeoutAction::kHold;
    } else {
      refuse(origin, "cpg_timeout_action", "= '" + s + "' must be safe_pose or hold");
    }
  }
  if (const YAML::Node r = node["restart_on_clock_jump"]) {
    try {
      c.restart_on_clock_jump = r.as<bool>();
    } catch (const YAML::Exception&) {
      refuse(origin, "restart_on_clock_jump", "is not a boolean");
    }
  }
  const std::string err = c.validate();
  if (!err.empty()) throw std::invalid_argument(origin + ": " + err);
  return c;
}

ServoMuxConfig loadServoMuxConfig(const std::string& path) {
  return servoMuxConfigFromYaml(loadYamlFile<std::invalid_argument>(path, "servo_mux config"), path);
}

}  // namespace asc_fish

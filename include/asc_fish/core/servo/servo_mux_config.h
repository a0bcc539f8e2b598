#pragma once
// ServoMuxConfig from YAML (config/servo_mux.yaml), so the in-process Rollout and the servo_mux node
// guard the servo command with the same numbers. Only the keys of the core ServoMuxConfig are read:
//   compensation_limit, cpg_timeout, compensation_timeout, cpg_timeout_action (safe_pose | hold),
//   safe_pose, lower_limits, upper_limits, max_speed (4 numbers each), max_dt, restart_on_clock_jump,
//   max_stamp_lead, max_stamp_lag,
//   rate (Hz: period = 1 / rate).
// A missing key keeps the ServoMuxConfig default; the node-only keys of that file (trigger,
// wait_for_compensation, ...) are ignored. Wrong types, NaN/Inf, lists of the wrong length and values
// that ServoMuxConfig::validate() refuses throw std::invalid_argument naming the origin and the key.
#include <string>

#include "asc_fish/core/servo/servo_mux.h"

namespace YAML {
class Node;
}

namespace asc_fish {

ServoMuxConfig servoMuxConfigFromYaml(const YAML::Node& node, const std::string& origin);
// Throws std::invalid_argument also when the file cannot be read or parsed (naming the path).
ServoMuxConfig loadServoMuxConfig(const std::string& path);

}  // namespace asc_fish

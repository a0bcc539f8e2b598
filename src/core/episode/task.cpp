#include "asc_fish/core/episode/task.h"

#include "asc_fish/core/episode/path.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include "asc_fish/core/util/yaml_file.h"
#include "asc_fish/core/util/to_text.h"

namespace asc_fish {
namespace {


double readNumber(const YAML::Node& map, const std::string& key, const std::string& origin,
                  const std::string& prefix) {
  const YAML::Node v = map[key];
  if (!v) throw TaskError(origin + ": missing key '" + prefix + key + "'");
  double d;
  try {
    d = v.as<double>();
  } catch (const YAML::Exception&) {
    throw TaskError(origin + ": key '" + prefix + key + "' is not a number");
  }
  if (!std::isfinite(d)) throw TaskError(origin + ": key '" + prefix + key + "' = " + toText(d) + " is not finite");
  return d;
}

YAML::Node readMap(const YAML::Node& map, const std::string& key, const std::string& origin) {
  const YAML::Node v = map[key];
  if (!v) throw TaskError(origin + ": missing key '" + key + "'");
  if (!v.IsMap()) throw TaskError(origin + ": key '" + key + "' must be a map");
  return v;
}

bool finitePose(const FishState& s) {
  return std::isfinite(s.pose.x) && std::isfinite(s.pose.y) && std::isfinite(s.pose.yaw) &&
         std::isfinite(s.v_forward) && std::isfinite(s.energy) && std::isfinite(s.time) &&
         s.tau.allFinite() && s.dq.allFinite() && s.q.allFinite();
}

}  // namespace

void TaskSpec::validate() const {
  const std::string who = "task '" + name + "': ";
  if (!std::isfinite(start.x) || !std::isfinite(start.y) || !std::isfinite(start.yaw)) {
    throw TaskError(who + "start pose (" + toText(start.x) + ", " + toText(start.y) + ", " + toText(start.yaw) +
                    ") is not finite");
  }
  if (targets.empty()) throw TaskError(who + "targets is empty");
  for (std::size_t i = 0; i < targets.size(); ++i) {
    if (!targets[i].allFinite()) throw TaskError(who + "targets[" + std::to_string(i) + "] is not finite");
  }
  if (!std::isfinite(reach_radius) || reach_radius <= 0.0) {
    throw TaskError(who + "reach_radius = " + toText(reach_radius) + " must be > 0");
  }
  if (!std::isfinite(time_limit) || time_limit <= 0.0) {
    throw TaskError(who + "time_limit = " + toText(time_limit) + " must be > 0");
  }
  const Eigen::Vector2d s(start.x, start.y);
  // The deviation is relative to the start-goal distance, and a goal already reached is no task.
  if ((targets.front() - s).norm() <= reach_radius) {
    throw TaskError(who + "targets[0] is within reach_radius of the start");
  }
  if ((targets.back() - s).norm() <= reach_radius) {
    throw TaskError(who + "the last target is within reach_radius of the start");
  }
  for (std::size_t i = 1; i < targets.size(); ++i) {
    if ((targets[i] - targets[i - 1]).norm() <= reach_radius) {
      throw TaskError(who + "targets[" + std::to_string(i) + "] is within reach_radius of targets[" +
                      std::to_string(i - 1) + "]");
    }
  }
  try {
    reward.validate();
  } catch (const std::invalid_argument& e) {
    throw TaskError(who + e.what());
  }
}

TaskSpec taskSpecFromYaml(const YAML::Node& node, const std::string& origin) {
  if (!node.IsMap()) throw TaskError(origin + ": a task must be a map");
  refuseUnknownKeys<TaskError>(node, {"name", "start", "targets", "reach_radius", "time_limit", "reward", "train_config"},
                               origin, "");
  TaskSpec t;
  if (node["name"]) t.name = node["name"].as<std::string>();
  const YAML::Node start = readMap(node, "start", origin);
  refuseUnknownKeys<TaskError>(start, {"x", "y", "yaw"}, origin, "start.");
  t.start.x = readNumber(start, "x", origin, "start.");
  t.start.y = readNumber(start, "y", origin, "start.");
  t.start.yaw = start["yaw"] ? readNumber(start, "yaw", origin, "start.") : 0.0;

  const YAML::Node targets = node["targets"];
  if (!targets) throw TaskError(origin + ": missing key 'targets'");
  if (!targets.IsSequence() || targets.size() == 0) {
    throw TaskError(origin + ": key 'targets' must be a non-empty list of [x, y]");
  }
  for (std::size_t i = 0; i < targets.size(); ++i) {
    const std::string key = "targets[" + std::to_string(i) + "]";
    const YAML::Node p = targets[i];
    if (!p.IsSequence() || p.size() != 2) throw TaskError(origin + ": key '" + key + "' must be [x, y]");
    Eigen::Vector2d v;
    for (int c = 0; c < 2; ++c) {
      try {
        v(c) = p[c].as<double>();
      } catch (const YAML::Exception&) {
        throw TaskError(origin + ": key '" + key + "' is not a pair of numbers");
      }
    }
    if (!v.allFinite()) throw TaskError(origin + ": key '" + key + "' is not finite");
    t.targets.push_back(v);
  }
  t.reach_radius = readNumber(node, "reach_radius", origin, "");
  if (t.reach_radius <= 0.0) throw TaskError(origin + ": key 'reach_radius' = " + toText(t.reach_radius) + " must be > 0");
  t.time_limit = readNumber(node, "time_limit", origin, "");
  if (t.time_limit <= 0.0) throw TaskError(origin + ": key 'time_limit' = " + toText(t.time_limit) + " must be > 0");
  const YAML::Node reward = readMap(node, "reward", origin);
  refuseUnknownKeys<TaskError>(reward, {"v_cap", "beta"}, origin, "reward.");
  t.reward.v_cap = readNumber(reward, "v_cap", origin, "reward.");
  if (t.reward.v_cap <= 0.0) throw TaskError(origin + ": key 'reward.v_cap' = " + toText(t.reward.v_cap) + " must be > 0");
  t.reward.beta = readNumber(reward, "beta", origin, "reward.");
  if (t.reward.beta < 0.0) throw TaskError(origin + ": key 'reward.beta' = " + toText(t.reward.beta) + " must be >= 0");
  if (const YAML::Node tc = node["train_config"]) {
    t.train_config = tc.IsScalar() ? tc.as<std::string>() : std::string();
    const std::string ext = ".yaml";
    if (t.train_config.size() <= ext.size() || t.train_config.compare(t.train_config.size() - ext.size(), ext.size(), ext) != 0) {
      throw TaskError(origin + ": key 'train_config' must name a training config file (*.yaml)");
    }
  }
  validateFrom<TaskError>(t, origin);
  return t;
}

TaskSpec loadTaskSpec(const std::string& path) {
  TaskSpec t = taskSpecFromYaml(loadYamlFile<TaskError>(path, "task"), path);
  if (!t.train_config.empty()) {
    const std::filesystem::path config = std::filesystem::absolute(std::filesystem::path(path).parent_path() / t.train_config);
    if (!std::filesystem::is_regular_file(config)) {
      throw TaskError(path + ": key 'train_config' = '" + t.train_config + "': no such file " + config.lexically_normal().string());
    }
    t.train_config = config.lexically_normal().string();
  }
  return t;
}

std::string taskSpecToYaml(const TaskSpec& t) {
  std::ostringstream o;
  o.precision(17);
  o << "name: " << t.name << "\n";
  o << "start: {x: " << t.start.x << ", y: " << t.start.y << ", yaw: " << t.start.yaw << "}\n";
  o << "targets: [";
  for (std::size_t i = 0; i < t.targets.size(); ++i) {
    o << (i ? ", " : "") << "[" << t.targets[i].x() << ", " << t.targets[i].y() << "]";
  }
  o << "]\n";
  o << "reach_radius: " << t.reach_radius << "\n";
  o << "time_limit: " << t.time_limit << "\n";
  o << "reward: {v_cap: " << t.reward.v_cap << ", beta: " << t.reward.beta << "}\n";
  if (!t.train_config.empty()) o << "train_config: \"" << t.train_config << "\"\n";
  return o.str();
}

const char* toString(DoneReason reason) {
  switch (reason) {
    case DoneReason::kNone: return "running";
    case DoneReason::kReachedTarget: return "reached_target";
    case DoneReason::kPassedTarget: return "passed_target";
    case DoneReason::kTimeLimit: return "time_limit";
    case DoneReason::kDiverged: return "diverged";
    case DoneReason::kLeftTank: return "left_tank";
  }
  return "?";
}

Task::Task(const TaskSpec& spec) : spec_(spec), reward_((spec.validate(), spec.reward)) {}

void Task::reset() {
  index_ = 0;
  last_energy_ = 0.0;
  reason_ = DoneReason::kNone;
}

TaskStep Task::diverge() {
  reason_ = DoneReason::kDiverged;
  TaskStep r;
  r.target_index = index_;
  r.done = true;
  r.reason = reason_;
  return r;
}

TaskStep Task::end(TaskStep step, DoneReason reason) {
  if (!done()) reason_ = reason;
  step.done = true;
  step.reason = reason_;
  return step;
}

TaskStep Task::update(const FishState& state, double dt) {
  if (!std::isfinite(dt) || dt <= 0.0) {
    throw std::invalid_argument("Task::update: dt = " + toText(dt) + " must be finite and > 0");
  }
  if (done()) throw std::logic_error("Task::update after the episode ended (" + std::string(toString(reason_)) + ")");
  if (!finitePose(state)) return diverge();

  TaskStep r;
  r.target_index = index_;
  const double power = (state.energy - last_energy_) / dt;
  last_energy_ = state.energy;
  r.reward = reward_(state, currentTarget(), power);

  const Eigen::Vector2d nose(state.pose.x, state.pose.y);
  const bool last = index_ + 1 == static_cast<int>(spec_.targets.size());
  const WaypointEvent event = waypointEvent(nose, currentTarget(), legStart(index_), spec_.reach_radius);
  r.waypoint_reached = event == WaypointEvent::kReached;
  r.waypoint_missed = event == WaypointEvent::kMissed;
  if (r.waypoint_reached || r.waypoint_missed) {
    if (last) {
      reason_ = r.waypoint_reached ? DoneReason::kReachedTarget : DoneReason::kPassedTarget;
    } else {
      ++index_;
    }
  }
  if (reason_ == DoneReason::kNone && state.time >= spec_.time_limit - 1e-9) reason_ = DoneReason::kTimeLimit;
  r.done = done();
  r.reason = reason_;
  return r;
}

Eigen::Vector2d Task::legStart(int i) const {
  return i == 0 ? Eigen::Vector2d(spec_.start.x, spec_.start.y) : spec_.targets[i - 1];
}

double Task::routeLength() const {
  double len = (spec_.targets.front() - Eigen::Vector2d(spec_.start.x, spec_.start.y)).norm();
  for (std::size_t i = 1; i < spec_.targets.size(); ++i) len += (spec_.targets[i] - spec_.targets[i - 1]).norm();
  return len;
}

double Task::remainingRoute(const Eigen::Vector2d& p) const {
  double len = (currentTarget() - p).norm();
  for (std::size_t i = index_ + 1; i < spec_.targets.size(); ++i) len += (spec_.targets[i] - spec_.targets[i - 1]).norm();
  return len;
}

}  // namespace asc_fish

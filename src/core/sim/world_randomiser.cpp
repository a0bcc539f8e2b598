#include "asc_fish/core/sim/world_randomiser.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <set>
#include <stdexcept>

#include "asc_fish/core/util/random.h"
#include "asc_fish/core/util/to_text.h"
#include "asc_fish/core/util/yaml_file.h"

namespace asc_fish {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kMaxDelayTicks = 50;  // as WorldParams::validate
constexpr std::uint64_t kWorldStream = 1;
constexpr std::uint64_t kNoiseStream = 2;

[[noreturn]] void refuse(const std::string& key, const std::string& why) {
  throw std::invalid_argument("randomisation: " + key + " " + why);
}

void requireOrdered(const std::string& key, const Range& r) {
  if (!std::isfinite(r.lo) || !std::isfinite(r.hi)) refuse(key, "must be finite, got [" + toText(r.lo, 10) + ", " + toText(r.hi, 10) + "]");
  if (r.lo > r.hi) refuse(key, "has lo " + toText(r.lo, 10) + " > hi " + toText(r.hi, 10));
}
// A scale that multiplies a quantity which must stay positive (a mass, a gain).
void requirePositiveScale(const std::string& key, const Range& r) {
  requireOrdered(key, r);
  if (!(r.lo > 0.0)) refuse(key, "must be > 0 (a scale of a positive quantity), got lo " + toText(r.lo, 10));
}
void requireNonNegative(const std::string& key, const Range& r) {
  requireOrdered(key, r);
  if (r.lo < 0.0) refuse(key, "must be >= 0, got lo " + toText(r.lo, 10));
}

void requireOnlyKeys(const YAML::Node& node, const std::string& where, const std::set<std::string>& known) {
  if (!node.IsMap()) refuse(where.empty() ? "the document" : where, "must be a map");
  for (const auto& kv : node) {
    const std::string k = kv.first.as<std::string>();
    if (!known.count(k)) {
      std::string list;
      for (const auto& n : known) list += (list.empty() ? "" : ", ") + n;
      refuse(where.empty() ? k : where + "." + k, "is not a known key (known: " + list + ")");
    }
  }
}

double number(const YAML::Node& n, const std::string& key) {
  if (!n.IsScalar()) refuse(key, "must be a number");
  try {
    return n.as<double>();
  } catch (const YAML::Exception&) {
    refuse(key, "must be a number, got '" + n.Scalar() + "'");
  }
}

Range range(const YAML::Node& n, const std::string& key) {
  if (!n.IsSequence() || n.size() != 2) refuse(key, "must be a range [lo, hi]");
  return Range{number(n[0], key + "[0]"), number(n[1], key + "[1]")};
}

void readRange(const YAML::Node& parent, const char* name, const std::string& key, Range* out) {
  if (parent[name]) *out = range(parent[name], key);
}

}  // namespace

const char* toString(RandomisedPhases p) {
  switch (p) {
    case RandomisedPhases::kAll: return "all";
    case RandomisedPhases::kEs: return "es";
    case RandomisedPhases::kCompensator: return "compensator";
  }
  return "?";
}

void RandomisationConfig::validate() const {
  requireNonNegative("fluid_scale.body", body_fluid_scale);
  requireNonNegative("fluid_scale.fin", fin_fluid_scale);
  requirePositiveScale("kp_scale", kp_scale);
  requirePositiveScale("mass_scale", mass_scale);
  requirePositiveScale("inertia_scale", inertia_scale);
  requireNonNegative("current.speed", current_speed);
  requireOrdered("current.direction_deg", current_direction_deg);
  requireOrdered("start.x", start_x);
  requireOrdered("start.y", start_y);
  requireOrdered("start.yaw_deg", start_yaw_deg);
  observation_noise.validate();
  requireOrdered("servo_zero", servo_zero);
  if (std::abs(servo_zero.lo) > kMaxServoZero || std::abs(servo_zero.hi) > kMaxServoZero) {
    refuse("servo_zero", "must be within +-" + toText(kMaxServoZero, 10) + " rad, got [" + toText(servo_zero.lo, 10) +
                             ", " + toText(servo_zero.hi, 10) + "]");
  }
  if (delay_lo > delay_hi) refuse("delay_ticks", "has lo " + std::to_string(delay_lo) + " > hi " + std::to_string(delay_hi));
  if (delay_lo < 0 || delay_hi > kMaxDelayTicks) {
    refuse("delay_ticks", "must be within [0, " + std::to_string(kMaxDelayTicks) + "], got [" +
                              std::to_string(delay_lo) + ", " + std::to_string(delay_hi) + "]");
  }
}

RandomisationConfig randomisationConfigFromYaml(const YAML::Node& root, const std::string& origin) {
  try {
    RandomisationConfig c;
    if (root.IsNull()) {
      c.validate();
      return c;
    }
    requireOnlyKeys(root, "", {"enabled", "fluid_scale", "kp_scale", "mass_scale", "inertia_scale", "current",
                               "start", "observation_noise", "delay_ticks", "servo_zero", "phases"});
    if (root["enabled"]) {
      try {
        c.enabled = root["enabled"].as<bool>();
      } catch (const YAML::Exception&) {
        refuse("enabled", "must be true or false");
      }
    }
    if (const YAML::Node f = root["fluid_scale"]) {
      requireOnlyKeys(f, "fluid_scale", {"body", "fin"});
      readRange(f, "body", "fluid_scale.body", &c.body_fluid_scale);
      readRange(f, "fin", "fluid_scale.fin", &c.fin_fluid_scale);
    }
    readRange(root, "kp_scale", "kp_scale", &c.kp_scale);
    readRange(root, "mass_scale", "mass_scale", &c.mass_scale);
    readRange(root, "inertia_scale", "inertia_scale", &c.inertia_scale);
    readRange(root, "servo_zero", "servo_zero", &c.servo_zero);
    if (const YAML::Node cur = root["current"]) {
      requireOnlyKeys(cur, "current", {"speed", "direction_deg"});
      readRange(cur, "speed", "current.speed", &c.current_speed);
      readRange(cur, "direction_deg", "current.direction_deg", &c.current_direction_deg);
    }
    if (const YAML::Node s = root["start"]) {
      requireOnlyKeys(s, "start", {"x", "y", "yaw_deg"});
      readRange(s, "x", "start.x", &c.start_x);
      readRange(s, "y", "start.y", &c.start_y);
      readRange(s, "yaw_deg", "start.yaw_deg", &c.start_yaw_deg);
    }
    if (const YAML::Node n = root["observation_noise"]) {
      requireOnlyKeys(n, "observation_noise",
                      {"position", "heading", "speed", "yaw_rate", "joint_angle", "joint_velocity"});
      ObservationNoise& o = c.observation_noise;
      for (const auto& [name, slot] :
           {std::pair<const char*, double*>{"position", &o.position}, {"heading", &o.heading}, {"speed", &o.speed},
            {"yaw_rate", &o.yaw_rate}, {"joint_angle", &o.joint_angle}, {"joint_velocity", &o.joint_velocity}}) {
        if (n[name]) *slot = number(n[name], std::string("observation_noise.") + name);
      }
    }
    if (const YAML::Node d = root["delay_ticks"]) {
      const Range r = range(d, "delay_ticks");
      if (r.lo != std::floor(r.lo) || r.hi != std::floor(r.hi)) refuse("delay_ticks", "must be whole ticks");
      if (std::fabs(r.lo) > 1e6 || std::fabs(r.hi) > 1e6) refuse("delay_ticks", "is out of range");
      c.delay_lo = static_cast<int>(r.lo);
      c.delay_hi = static_cast<int>(r.hi);
    }
    if (const YAML::Node ph = root["phases"]) {
      const std::string v = ph.IsScalar() ? ph.Scalar() : std::string();
      if (v == "all") c.phases = RandomisedPhases::kAll;
      else if (v == "es") c.phases = RandomisedPhases::kEs;
      else if (v == "compensator") c.phases = RandomisedPhases::kCompensator;
      else refuse("phases", "must be all, es or compensator, got '" + v + "'");
    }
    c.validate();
    return c;
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(origin + ": " + e.what());
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(origin + ": " + e.what());
  }
}

RandomisationConfig loadRandomisationConfig(const std::string& path) {
  return randomisationConfigFromYaml(loadYamlFile<std::invalid_argument>(path, "randomisation config"), path);
}

std::string defaultRandomisationConfigPath() { return std::string(ASC_FISH_SOURCE_DIR) + "/config/randomisation.yaml"; }

WorldRandomiser::WorldRandomiser(const RandomisationConfig& config, const WorldParams& nominal)
    : config_(config), nominal_(nominal) {
  config_.validate();
  nominal_.validate();
}

EpisodeWorld WorldRandomiser::draw(std::uint64_t seed, std::uint64_t index) const {
  EpisodeWorld w = nominalWorld(nominal_);
  w.noise_seed = episodeSeed(seed, index, kNoiseStream);
  if (!config_.enabled) return w;

  Rng rng(episodeSeed(seed, index, kWorldStream));
  auto u = [&rng](const Range& r) { return rng.uniform(r.lo, r.hi); };
  // Fixed order; one draw each whatever the range (see the header).
  const double body = u(config_.body_fluid_scale);
  const double fin = u(config_.fin_fluid_scale);
  const double kp = u(config_.kp_scale);
  const double mass = u(config_.mass_scale);
  const double inertia = u(config_.inertia_scale);
  const double speed = u(config_.current_speed);
  const double direction = u(config_.current_direction_deg) * kPi / 180.0;
  const double sx = u(config_.start_x);
  const double sy = u(config_.start_y);
  const double syaw = u(config_.start_yaw_deg) * kPi / 180.0;
  const int span = config_.delay_hi - config_.delay_lo + 1;
  const int delay = config_.delay_lo + static_cast<int>(rng.uniformInt(static_cast<std::uint64_t>(span)));
  for (int i = 0; i < kNumJoints; ++i) w.params.servo_zero[i] = nominal_.servo_zero[i] + u(config_.servo_zero);

  for (int i = 0; i < kNumFluidCoefficients; ++i) {
    w.params.body_fluid[i] = nominal_.body_fluid[i] * body;
    w.params.fin_fluid[i] = nominal_.fin_fluid[i] * fin;
  }
  w.params.kp = nominal_.kp * kp;
  w.params.mass_scale = nominal_.mass_scale * mass;
  w.params.inertia_scale = nominal_.inertia_scale * inertia;
  // The current adds to the nominal model's own (zero in models/fish.xml); it is horizontal because
  // the fish swims in a plane.
  w.params.wind[0] = nominal_.wind[0] + speed * std::cos(direction);
  w.params.wind[1] = nominal_.wind[1] + speed * std::sin(direction);
  w.params.wind[2] = nominal_.wind[2];
  w.params.command_delay_ticks = delay;
  w.start_offset = Pose2D{sx, sy, syaw};
  w.noise = config_.observation_noise;
  return w;
}

}  // namespace asc_fish

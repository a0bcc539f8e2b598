#pragma once
// WorldRandomiser: the world of episode k of a randomised training (or of a seeded robustness
// sample), drawn from ranges (config/randomisation.yaml) by its own random stream seeded by
// (seed, k) alone. So episode k's world does not depend on which thread runs it, on the order the
// episodes run in, or on any other random stream; the trainer calls draw(seed, k) for its k-th
// episode.
//
// All ranges are uniform on [lo, hi]; a missing key leaves that quantity nominal.
//   enabled: true                     # false: draw() returns the nominal world (an off switch)
//   fluid_scale: {body: [0.8, 1.2], fin: [0.8, 1.2]}  # multiply all 5 fluidcoef of the class
//   kp_scale: [0.75, 1.25]            # multiplies the servo K_p
//   mass_scale: [0.9, 1.1]            # multiplies every link's mass
//   inertia_scale: [0.9, 1.1]         # multiplies every link's inertia
//   current:                          # steady water velocity (MuJoCo's opt.wind), horizontal
//     speed: [0.0, 0.03]              # m/s
//     direction_deg: [-180, 180]      # direction the water flows to, from the world x axis
//   start:                            # offset of the task's start pose
//     x: [-0.05, 0.05]                # m
//     y: [-0.05, 0.05]                # m
//     yaw_deg: [-10, 10]
//   observation_noise: {position: 0.005, heading: 0.02, speed: 0.01, yaw_rate: 0.05,
//                       joint_angle: 0.005, joint_velocity: 0.1}   # stds (ObservationNoise)
//   delay_ticks: [0, 2]               # integers, servo command delay in control ticks
//   servo_zero: [-0.03, 0.03]         # rad, added to each servo's zero (WorldParams zero_joint1..4),
//                                     # each servo drawn on its own; drawn after everything above, so
//                                     # adding it leaves the other draws as they were
//   phases: all                       # which training episodes are randomised: all, es (the ES
//                                     # generations only) or compensator (its episodes only); the
//                                     # others run in the nominal world. Read by the trainers, not
//                                     # by draw().
// Refused, with the key named (std::invalid_argument): lo > hi, a mass/inertia/K_p scale range
// reaching 0 or below, a fluid scale or current speed below 0, a negative noise std, a delay outside
// [0, 50], a servo_zero beyond +-kMaxServoZero, a phases other than all|es|compensator, non-numbers, and unknown keys.
#include <array>
#include <cstdint>
#include <string>

#include "asc_fish/core/sim/episode_world.h"
#include "asc_fish/core/sim/world_params.h"

namespace YAML {
class Node;
}

namespace asc_fish {

struct Range {
  double lo = 0.0;
  double hi = 0.0;
};

// The training episodes a randomised training runs in drawn worlds (RandomisationConfig::phases).
enum class RandomisedPhases { kAll, kEs, kCompensator };
const char* toString(RandomisedPhases p);

struct RandomisationConfig {
  bool enabled = true;
  Range body_fluid_scale{1.0, 1.0};
  Range fin_fluid_scale{1.0, 1.0};
  Range kp_scale{1.0, 1.0};
  Range mass_scale{1.0, 1.0};
  Range inertia_scale{1.0, 1.0};
  Range current_speed{0.0, 0.0};       // m/s
  Range current_direction_deg{0.0, 0.0};
  Range start_x{0.0, 0.0};             // m
  Range start_y{0.0, 0.0};             // m
  Range start_yaw_deg{0.0, 0.0};
  ObservationNoise observation_noise;
  int delay_lo = 0;
  int delay_hi = 0;
  Range servo_zero{0.0, 0.0};          // rad, added to each servo's nominal zero
  RandomisedPhases phases = RandomisedPhases::kAll;

  // Throws std::invalid_argument naming the YAML key (e.g. "kp_scale", "fluid_scale.fin").
  void validate() const;
};

RandomisationConfig randomisationConfigFromYaml(const YAML::Node& node, const std::string& origin);
// Throws std::invalid_argument naming the file (and the key) when it cannot be read or is refused.
RandomisationConfig loadRandomisationConfig(const std::string& path);
// The shipped config/randomisation.yaml.
std::string defaultRandomisationConfigPath();

class WorldRandomiser {
 public:
  // `nominal` is the world the scales multiply (worldParamsOf(the model)). Validates config.
  WorldRandomiser(const RandomisationConfig& config, const WorldParams& nominal);

  // The world of episode `index` of a run seeded `seed`. Pure: the same (seed, index) gives the same
  // world on every call, thread and machine (mt19937_64 and our own transforms). Every quantity is
  // drawn in a fixed order even when its range is a point, so narrowing one range does not change
  // what the others draw. Disabled: nominalWorld(nominal), with noise_seed still set.
  EpisodeWorld draw(std::uint64_t seed, std::uint64_t index) const;

  const RandomisationConfig& config() const { return config_; }
  const WorldParams& nominal() const { return nominal_; }

 private:
  RandomisationConfig config_;
  WorldParams nominal_;
};

}  // namespace asc_fish

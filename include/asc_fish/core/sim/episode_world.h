#pragma once
// EpisodeWorld: everything about one episode's world that differs from the nominal simulation (issue
// 14's randomised training and robustness evaluation): the physical parameters written into the
// model, an offset of the task's start pose, the noise on what the compensator observes, and the
// seed of that noise. Rollout::Options::world runs an episode in it; WorldRandomiser draws one per
// (seed, episode index).
#include <cstdint>
#include <string>

#include "asc_fish/core/sim/fish_types.h"
#include "asc_fish/core/util/random.h"
#include "asc_fish/core/sim/world_params.h"

namespace asc_fish {

// Standard deviations of zero-mean Gaussian noise added, independently every control tick, to the
// fields of the state the compensator sees (the simulator, the task and the metrics see the truth).
// What a real fish's sensors get wrong: its IMU heading, its speed estimate, its servo feedback.
struct ObservationNoise {
  double position = 0.0;        // m, on x and y (the distance and bearing to the target)
  double heading = 0.0;         // rad, on the yaw
  double speed = 0.0;           // m/s, on the forward and lateral speed
  double yaw_rate = 0.0;        // rad/s
  double joint_angle = 0.0;     // rad, on each q
  double joint_velocity = 0.0;  // rad/s, on each dq

  bool isZero() const;
  // Throws std::invalid_argument naming the field ("observation_noise.heading") when a std is
  // negative or not finite.
  void validate() const;
};

struct EpisodeWorld {
  WorldParams params;          // absolute values, written with applyWorldParams; its
                               // command_delay_ticks delays the servo commands
  Pose2D start_offset;         // added to the task's start pose (x, y in the world frame, yaw)
  ObservationNoise noise;
  std::uint64_t noise_seed = 0;  // seeds the observation-noise stream of the episode

  // Validates params and noise (std::invalid_argument naming the key) and the offset (finite).
  void validate() const;
};

// The nominal world of a model: its own parameters, no offset, no noise, no delay.
EpisodeWorld nominalWorld(const WorldParams& nominal);

// s with the noise added, drawing exactly 2 + 1 + 2 + 1 + 4 + 4 = 14 normals from rng in a fixed
// order (so a stream gives the same noise whichever fields are zero). The world-frame velocity is
// recomputed from the noisy speeds and heading so the copy stays self-consistent.
FishState noisyObservation(const FishState& s, const ObservationNoise& noise, Rng* rng);

// splitmix64's finaliser: a well-mixed 64-bit word from any 64-bit word (for deriving seeds).
std::uint64_t mixSeed(std::uint64_t x);
// A seed for stream `stream` of episode `index` of a run seeded `seed`. Distinct streams (the world
// draw, the observation noise) of the same episode are independent.
std::uint64_t episodeSeed(std::uint64_t seed, std::uint64_t index, std::uint64_t stream);

// "kp=4.4 mass_scale=0.95 ... wind=(0.01,-0.02,0) start_offset=(..) delay=1" for logs and CSVs.
std::string describe(const EpisodeWorld& w);

}  // namespace asc_fish

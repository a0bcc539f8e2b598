#pragma once
// TrainingWorlds: the world each training episode of a randomised training runs in, one rule for
// every backend (InprocBackend draws it for its Rollouts, SerialBackend hands it to the graph), so
// a run is randomised the same whichever backend runs it. An ES generation runs in the world drawn
// for the number of episodes before it, shared by its whole population (the ranking compares
// parameters, not worlds); a compensator episode in the world drawn for its own index. The file's
// `phases` limits that to the ES generations (es) or the compensator episodes (compensator); the
// others run in the nominal world, as do verification and evaluation episodes (not training).
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "asc_fish/core/sim/episode_world.h"
#include "asc_fish/core/sim/world_randomiser.h"

namespace asc_fish {

class TrainingWorlds {
 public:
  // Nominal training: every episode in the nominal world.
  TrainingWorlds() = default;
  // Randomised from this file (config/randomisation.yaml's layout) about `nominal` (the model's own
  // world); `seed` is the run's. Throws std::invalid_argument naming the file when it cannot be
  // read or is refused.
  TrainingWorlds(const std::string& randomisation_path, std::uint64_t seed, const WorldParams& nominal);

  bool randomised() const { return randomiser_.has_value(); }
  // Null: the nominal world (Rollout's default, a graph's restored world).
  std::unique_ptr<EpisodeWorld> esGeneration(long first_episode) const;
  std::unique_ptr<EpisodeWorld> compensatorEpisode(long episode) const;
  // The k-th verification world (TrainConfig::verify_worlds): every quantity of the file, whatever
  // its `phases`, from a stream of its own (the same k, the same world, in every phase and backend).
  std::unique_ptr<EpisodeWorld> verification(int k) const;

 private:
  std::unique_ptr<EpisodeWorld> draw(long episodes) const;

  std::optional<WorldRandomiser> randomiser_;
  std::uint64_t seed_ = 0;
};

}  // namespace asc_fish

#include "asc_fish/core/training/training_worlds.h"

#include <filesystem>
#include <stdexcept>

namespace asc_fish {

TrainingWorlds::TrainingWorlds(const std::string& randomisation_path, std::uint64_t seed, const WorldParams& nominal)
    : seed_(seed) {
  if (!std::filesystem::exists(randomisation_path)) {
    throw std::invalid_argument("randomisation file '" + randomisation_path + "' cannot be read");
  }
  randomiser_.emplace(loadRandomisationConfig(randomisation_path), nominal);
}

std::unique_ptr<EpisodeWorld> TrainingWorlds::draw(long episodes) const {
  if (!randomiser_) return nullptr;
  return std::make_unique<EpisodeWorld>(randomiser_->draw(seed_, static_cast<std::uint64_t>(episodes)));
}

std::unique_ptr<EpisodeWorld> TrainingWorlds::esGeneration(long first_episode) const {
  if (randomiser_ && randomiser_->config().phases == RandomisedPhases::kCompensator) return nullptr;
  return draw(first_episode);
}

std::unique_ptr<EpisodeWorld> TrainingWorlds::compensatorEpisode(long episode) const {
  if (randomiser_ && randomiser_->config().phases == RandomisedPhases::kEs) return nullptr;
  return draw(episode);
}

std::unique_ptr<EpisodeWorld> TrainingWorlds::verification(int k) const {
  if (!randomiser_) return nullptr;
  // Another seed of the same splitmix chain: no training episode's world.
  constexpr std::uint64_t kVerificationStream = 0x7665726966790001ULL;
  return std::make_unique<EpisodeWorld>(randomiser_->draw(seed_ ^ kVerificationStream, static_cast<std::uint64_t>(k)));
}

}  // namespace asc_fish

#include "asc_fish/core/training/retried_training.h"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <stdexcept>

#include "asc_fish/core/training/results_io.h"

namespace asc_fish {

std::string attemptDir(const std::string& dir, int attempt) {
  return attempt == 0 ? dir : dir + "_retry" + std::to_string(attempt);
}

std::uint64_t attemptSeed(std::uint64_t seed, int attempt) { return seed + static_cast<std::uint64_t>(attempt); }

double summaryWallClock(const std::string& dir) {
  if (!std::filesystem::exists(std::filesystem::path(dir) / "summary.json")) return 0.0;
  return readSummaryJson(dir)["wall_clock_s"].as<double>(0.0);
}

RetriedTraining trainWithRetries(const FishSim& sim, const TaskSpec& task, const TrainConfig& config,
                                 const CpgParams& initial, const std::string& dir, int retries,
                                 const AttemptCheckFn& check, const TrainerProgressFn& progress,
                                 const std::atomic<bool>* stop, const FinetuneSource& from) {
  if (retries < 0) throw std::invalid_argument("retries = " + std::to_string(retries) + " must be >= 0");
  RetriedTraining result;
  for (int r = 0; r <= retries; ++r) {
    TrainConfig c = config;
    c.setSeed(attemptSeed(config.seed, r));
    const std::string d = attemptDir(dir, r);
    AscTrainer trainer(sim, task, c, initial, d, from);
    const bool done = trainer.run(progress, stop);
    result.episodes += trainer.episodes();
    if (!done) {
      result.stopped = true;
      return result;
    }
    result.wall_clock_s += summaryWallClock(d);
    const std::string why = check(d);
    if (why.empty()) {
      result.attempt = r;
      result.dir = d;
      return result;
    }
    result.misses.push_back(d + ": " + why);
  }
  return result;
}

}  // namespace asc_fish

#pragma once
// A training that is retried when its best controller misses (a path segment, or a
// family set, for which ES found no reaching episode must not stop the whole path or family).
// Attempt r (0..retries) trains the task with an AscTrainer of its own in attemptDir(dir, r) with
// seed attemptSeed(seed, r): another seed draws other ES perturbations, so a search that found no
// reaching gait gets another chance. After each attempt `check` runs the attempt's best controller
// (the caller knows from which state) and says why it misses, or "" when it reaches. Every attempt
// checkpoints and resumes by itself, so a killed run resumes at the attempt it was in (finished
// attempts are checked again, deterministically, not trained again).
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "asc_fish/core/training/asc_trainer.h"

namespace asc_fish {

// dir for attempt 0, dir + "_retry<r>" after it.
std::string attemptDir(const std::string& dir, int attempt);
// seed + attempt.
std::uint64_t attemptSeed(std::uint64_t seed, int attempt);
// The training wall-clock (s) a results folder's summary.json reports (0 when it has none).
double summaryWallClock(const std::string& dir);

struct RetriedTraining {
  bool stopped = false;              // a stop request ended an attempt (resumable)
  int attempt = -1;                  // the attempt that reached; -1: none did (or stopped)
  std::string dir;                   // its folder
  long episodes = 0;                 // training episodes of every attempt (a resumed one: its checkpoint's)
  double wall_clock_s = 0.0;         // the finished attempts' training wall-clock (their summaries)
  std::vector<std::string> misses;   // per failed attempt: "<dir>: <why>"
};

using AttemptCheckFn = std::function<std::string(const std::string& attempt_dir)>;

// Throws std::invalid_argument for retries < 0. Every attempt of a fine-tune starts from `from`.
RetriedTraining trainWithRetries(const FishSim& sim, const TaskSpec& task, const TrainConfig& config,
                                 const CpgParams& initial, const std::string& dir, int retries,
                                 const AttemptCheckFn& check, const TrainerProgressFn& progress = nullptr,
                                 const std::atomic<bool>* stop = nullptr, const FinetuneSource& from = {});

}  // namespace asc_fish

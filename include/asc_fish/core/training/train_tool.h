#pragma once
// What the training command-line tools (train_asc, train_path, train_family, evaluate_paths) and the
// trainer node do alike around their trainer: the progress line; the flags they all take, the --seed / --threads overrides of the
// training config, the stop flag Ctrl-C sets, the progress line of a trainer that trains parts in
// turn and the closing summary.
#include <atomic>
#include <string>

#include "asc_fish/core/training/adversarial_schedule.h"
#include "asc_fish/core/training/trainer.h"
#include "asc_fish/core/util/tool_args.h"

namespace asc_fish {

// "[cpg] phase 1/3 es0    round 0  episode   18/90  score ... elapsed 0:12  ETA 1:00": one progress
// line of a trainer (train_asc prints it, the trainer node logs it).
std::string progressLine(const TrainerProgress& p);

// A given --seed (>= 0) / --threads (>= 1) replaces the config's everywhere it is used (setSeed,
// setThreads); -1 keeps the config's. Not validated here: the caller validates after all overrides.
void overrideSeedAndThreads(TrainConfig& config, long seed, long threads);

// The training config a task trains with when none is given: the task file's train_config (the
// shipped one, TaskSpec::train_config), else the package's config/train.yaml. The one rule for
// train_asc, train_path, the trainer node and train.launch's both backends.
std::string trainConfigOf(const TaskSpec& task);

// The flags train_asc, train_path and train_family take alike, with their defaults: --config
// (empty: the task's, trainConfigOf; without a task config/train.yaml), --init (hand), --results
// (required), --model, --seed, --threads and --quiet.
struct TrainToolFlags {
  std::string config, init = "hand", results, model;
  long seed = -1, threads = -1;
  bool quiet = false;

  TrainToolFlags();  // the defaults (config and model in the source tree)
  // Adds them to args, beside the tool's own flags; parse reads argv with args and refuses a
  // missing --results.
  void addTo(ToolArgs& args);
  void parse(const ToolArgs& args, int argc, const char* const* argv);
  // The --config file (none given: `task`'s, else config/train.yaml) with --seed / --threads
  // applied, not yet validated.
  TrainConfig loadConfig(const TaskSpec* task = nullptr) const;
};

// From now on SIGINT and SIGTERM set the returned flag: the trainers stop at the next generation or
// episode, and the same command resumes.
const std::atomic<bool>* stopOnSignals();

// "[set 2/5] [cpg] phase 1/3 es0    episode ...": one progress line (flushed) of part `index` of
// `count` ("set", "segment") of a trainer that trains parts in turn.
void printPartProgress(const char* part, int index, int count, const TrainerProgress& p);

// Runs a trainer that trains parts in turn (PathTrainer, FamilyTrainer: run(progress, stop)) until
// it is done or a signal stops it, printing each part's progress unless quiet.
template <typename PartTrainer>
auto runPartTrainer(PartTrainer& trainer, const char* part, bool quiet) {
  const std::atomic<bool>* stop = stopOnSignals();
  return trainer.run([&](int i, int n, const TrainerProgress& p) {
    if (!quiet) printPartProgress(part, i, n, p);
  }, stop);
}

// "<tool>: stopped; run the same command again to resume" on stdout; returns 3, the tools' exit
// status for a resumable stop.
int reportStopped(const char* tool);

// results/summary.json to stdout, the last thing a finished tool prints.
void printSummary(const std::string& results);

}  // namespace asc_fish

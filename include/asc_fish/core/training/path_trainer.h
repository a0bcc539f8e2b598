#pragma once
// PathTrainer: a path by sub-goals, as the paper does ("dividing a path into subtasks of finite
// target points tracking ... the overall control law should be a combination"). Segment i is the
// task of reaching waypoint i (segmentTask); it is trained by an AscTrainer of its own in
// results_dir/segment_<i>/ whose every episode starts from the state in which segment i - 1's best
// controller reached waypoint i - 1 (TrainConfig::start: simulator, CPG oscillators, mux), so a
// segment is trained for the very pose, heading and CPG phase it will take over. Segment i > 0 starts
// its ES from segment i - 1's CPG parameters (the gait the fish is swimming when it takes over).
// A segment whose best controller misses its waypoint (ES found no reaching episode) is trained
// again with another seed, up to `retries` times (retried_training.h: segment_<i>_retry<r>/), before
// the path stops.
// Each AscTrainer checkpoints and resumes by itself, so a killed path training resumes too (a
// finished segment is not trained again; its hand-over state is recomputed, deterministically).
// At the end runPath runs the whole path as the graph does, and the folder gets path.yaml,
// segments.yaml, summary.json and trajectory.csv (docs/formats.md).
#include <atomic>
#include <functional>
#include <string>

#include "asc_fish/core/episode/path_rollout.h"
#include "asc_fish/core/training/asc_trainer.h"
#include "asc_fish/core/training/path_controller.h"

namespace asc_fish {

// A segment whose trained controller does not reach its waypoint in any attempt: the next one has no start.
class PathTrainingError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

using PathProgressFn = std::function<void(int segment, int segments, const TrainerProgress& p)>;

struct PathTrainResult {
  bool complete = false;      // every segment trained (false: stopped)
  PathRunResult run;          // the whole path, when complete
  long episodes = 0;          // training episodes of all segments
  double wall_clock_s = 0.0;  // training wall-clock summed over the segments' summaries
};

class PathTrainer {
 public:
  // Throws TaskError for a bad path (validatePath), std::invalid_argument for a bad config or retries < 0.
  // With `from` (training_start.h) segment 0 fine-tunes that results folder's controller.
  PathTrainer(const FishSim& sim, const TaskSpec& path, const TrainConfig& config, const CpgParams& initial,
              const std::string& results_dir, int retries = 2, const FinetuneSource& from = {});

  // Trains the segments not yet finished, in turn. Throws PathTrainingError naming the segment
  // whose controller misses its waypoint in every attempt, and each attempt's miss (summary.json is
  // written first, saying so).
  PathTrainResult run(const PathProgressFn& progress = nullptr, const std::atomic<bool>* stop = nullptr);

  std::string segmentDir(int i) const;

 private:
  void writeSummary(const PathTrainResult& r, int failed_segment) const;

  FishSim sim_;
  TaskSpec path_;
  TrainConfig config_;
  CpgParams initial_;
  FinetuneSource from_;
  std::string dir_;
  int retries_;
};

}  // namespace asc_fish

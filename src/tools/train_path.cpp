// A path by sub-goals (the paper's path tracking): one ASC controller per waypoint, each segment
// trained from the state in which the previous segment's controller reached its waypoint, then the
// whole path run as the graph runs it. Ctrl-C stops at the next generation or episode; running the
// same command again resumes (finished segments are kept).
#include <cstdio>
#include <iostream>
#include <string>

#include "asc_fish/core/training/training_start.h"
#include "asc_fish/core/training/path_trainer.h"
#include "asc_fish/core/training/train_tool.h"
#include "asc_fish/core/util/tool_args.h"

using namespace asc_fish;

namespace {

const char* kUsage =
    "usage: train_path --results DIR [--task config/task_waypoints.yaml] [--config FILE]\n"
    "                  [--init hand|random|random:N|PARAMS.yaml|RESULTS_DIR] [--seed N] [--threads N]\n"
    "                  [--retries N] [--model models/fish.xml] [--quiet]\n"
    "  --task: a task whose targets are the path's waypoints, reached in turn; each segment gets the\n"
    "          task's reach radius, time limit and reward\n"
    "  --config: the training config (default: the task's train_config, else config/train.yaml)\n"
    "  --init: segment 0's initial CPG (RESULTS_DIR: segment 0 fine-tunes that training's controller,\n"
    "          docs/training.md); segment i > 0 starts from segment i - 1's trained CPG\n"
    "  --retries: a segment whose best controller misses its waypoint is trained again with seed + r\n"
    "             in segment_<i>_retry<r>/, up to N times (default 2), before the path stops\n"
    "Exit status: 0 every waypoint reached, 1 an error (named), 2 a usage error, 3 stopped (resumable),\n"
    "4 trained but the path run misses a waypoint.\n";

}  // namespace

int main(int argc, char** argv) {
  std::string task_path = std::string(ASC_FISH_SOURCE_DIR) + "/config/task_waypoints.yaml";
  long retries = 2;
  TrainToolFlags f;
  ToolArgs args("train_path", kUsage);
  f.addTo(args);
  args.texts({{"--task", &task_path}});
  args.integers({{"--retries", &retries, 0, 20}});
  f.parse(args, argc, argv);
  try {
    const TaskSpec path = loadTaskSpec(task_path);
    TrainConfig config = f.loadConfig(&path);
    config.validate();
    const TrainingStart start = trainingStart(f.init, config.seed);
    FishSim sim(f.model);
    PathTrainer trainer(sim, path, config, start.cpg, f.results, static_cast<int>(retries), start.from);
    std::printf("train_path: path %s, %zu waypoints (one segment each), %ld training episodes per segment, "
                "%d threads, seed %lu -> %s\n",
                path.name.c_str(), path.targets.size(), plannedEpisodes(buildSchedule(config)), config.threads,
                static_cast<unsigned long>(config.seed), f.results.c_str());
    std::fflush(stdout);
    const PathTrainResult r = runPartTrainer(trainer, "segment", f.quiet);
    if (!r.complete) return reportStopped("train_path");
    std::printf("train_path: done: %ld episodes; results in %s (summary.json, segments.yaml, segment_<i>/)\n",
                r.episodes, f.results.c_str());
    printSummary(f.results);
    return r.run.success ? 0 : 4;
  } catch (const std::exception& e) {
    std::cerr << "train_path: " << e.what() << "\n";
    return 1;
  }
}

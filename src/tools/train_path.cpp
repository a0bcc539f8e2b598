// A path by sub-goals (the paper's path tracking): one ASC controller per waypoint, each segment
// trained from the state in which the previous segment's controller reached its waypoint, then the
// whole path run as the graph runs it. Ctrl-C stops at the next generation or episode; running the
// same command again resumes (finished segments are kept).
#include <atomic>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>

#include "asc_fish/core/cpg/random_gait.h"
#include "asc_fish/core/training/path_trainer.h"
#include "asc_fish/core/util/tool_args.h"

using namespace asc_fish;

namespace {

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }

const char* kUsage =
    "usage: train_path --results DIR [--task config/task_waypoints.yaml] [--config config/train.yaml]\n"
    "                  [--init hand|random|random:N|PARAMS.yaml] [--seed N] [--threads N]\n"
    "                  [--retries N] [--model models/fish.xml] [--quiet]\n"
    "  --task: a task whose targets are the path's waypoints, reached in turn; each segment gets the\n"
    "          task's reach radius, time limit and reward\n"
    "  --init: segment 0's initial CPG; segment i > 0 starts from segment i - 1's trained CPG\n"
    "  --retries: a segment whose best controller misses its waypoint is trained again with seed + r\n"
    "             in segment_<i>_retry<r>/, up to N times (default 2), before the path stops\n"
    "Exit status: 0 every waypoint reached, 1 an error (named), 2 a usage error, 3 stopped (resumable),\n"
    "4 trained but the path run misses a waypoint.\n";

}  // namespace

int main(int argc, char** argv) {
  const std::string src = ASC_FISH_SOURCE_DIR;
  std::string task_path = src + "/config/task_waypoints.yaml", config_path = src + "/config/train.yaml";
  std::string init = "hand", results, model = defaultModelPath();
  long seed = -1, threads = -1, retries = 2;
  bool quiet = false;
  ToolArgs args("train_path", kUsage);
  args.texts({{"--task", &task_path}, {"--config", &config_path}, {"--init", &init}, {"--results", &results},
              {"--model", &model}});
  args.integers({{"--seed", &seed, 0}, {"--threads", &threads, 1}, {"--retries", &retries, 0, 20}});
  args.switches({{"--quiet", &quiet}});
  args.parse(argc, argv);
  if (results.empty()) args.fail("--results DIR is required");
  try {
    const TaskSpec path = loadTaskSpec(task_path);
    TrainConfig config = loadTrainConfig(config_path);
    if (seed >= 0) config.setSeed(static_cast<std::uint64_t>(seed));
    if (threads > 0) config.setThreads(static_cast<int>(threads));
    config.validate();
    const CpgParams initial = initialGait(init, config.seed);
    FishSim sim(model);
    PathTrainer trainer(sim, path, config, initial, results, static_cast<int>(retries));
    std::printf("train_path: path %s, %zu waypoints (one segment each), %ld training episodes per segment, "
                "%d threads, seed %lu -> %s\n",
                path.name.c_str(), path.targets.size(), plannedEpisodes(buildSchedule(config)), config.threads,
                static_cast<unsigned long>(config.seed), results.c_str());
    std::fflush(stdout);
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    auto progress = [&](int segment, int segments, const TrainerProgress& p) {
      if (quiet) return;
      std::printf("[segment %d/%d] [%s] phase %d/%d %-6s episode %4ld/%ld  score %+.4f  speed %.3f m/s  energy %6.2f J\n",
                  segment + 1, segments, toString(p.phase->module), p.phase_index + 1, p.num_phases,
                  p.phase->name.c_str(), p.episode, p.total_episodes, p.score, p.speed_mps, p.energy_j);
      std::fflush(stdout);
    };
    const PathTrainResult r = trainer.run(progress, &g_stop);
    if (!r.complete) {
      std::printf("train_path: stopped; run the same command again to resume\n");
      return 3;
    }
    std::printf("train_path: done: %ld episodes; results in %s (summary.json, segments.yaml, segment_<i>/)\n",
                r.episodes, results.c_str());
    std::ifstream summary(results + "/summary.json");
    std::cout << summary.rdbuf();
    return r.run.success ? 0 : 4;
  } catch (const std::exception& e) {
    std::cerr << "train_path: " << e.what() << "\n";
    return 1;
  }
}

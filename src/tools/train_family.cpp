// The controller family (issue 16 part 2): one CPG set per bearing of the family spec, each trained
// as train_asc trains a task (from rest at the origin to the set's target; retried with another seed
// when its best controller misses), then the family file the graph's cpg_global loads
// (results/family.yaml). Ctrl-C stops at the next generation or episode; the same command again
// resumes (finished sets are kept).
#include <atomic>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "asc_fish/core/cpg/random_gait.h"
#include "asc_fish/core/training/family_trainer.h"
#include "asc_fish/core/util/tool_args.h"

using namespace asc_fish;

namespace {

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }

const char* kUsage =
    "usage: train_family --results DIR [--family config/family.yaml] [--config config/train.yaml]\n"
    "                    [--init hand|random|random:N|PARAMS.yaml] [--seed N] [--threads N]\n"
    "                    [--model models/fish.xml] [--quiet]\n"
    "  --family: the family spec (sets: blend bearing and training target; the spec's rounds override\n"
    "            the config's, retries: attempts with seed + r after a set that misses its target)\n"
    "  writes DIR/family.yaml (cpg_global ~params_file, evaluate_family --family), DIR/summary.json and\n"
    "  DIR/set_<i>/ (a train_asc results folder per set; set_<i>_retry<r>/ for a retry)\n"
    "Exit status: 0 done, 1 an error (named; a set that misses in every attempt), 2 a usage error,\n"
    "3 stopped (resumable).\n";

}  // namespace

int main(int argc, char** argv) {
  const std::string src = ASC_FISH_SOURCE_DIR;
  std::string spec_path = src + "/config/family.yaml", config_path = src + "/config/train.yaml";
  std::string init = "hand", results, model = defaultModelPath();
  long seed = -1, threads = -1;
  bool quiet = false;
  ToolArgs args("train_family", kUsage);
  args.texts({{"--family", &spec_path}, {"--config", &config_path}, {"--init", &init}, {"--results", &results},
              {"--model", &model}});
  args.integers({{"--seed", &seed, 0}, {"--threads", &threads, 1}});
  args.switches({{"--quiet", &quiet}});
  // Started by roslaunch (train.launch task:=family) it also gets __name:= and __log:=: not its flags.
  std::vector<const char*> own;
  for (int i = 0; i < argc; ++i) {
    if (std::string(argv[i]).rfind("__", 0) != 0 || std::string(argv[i]).find(":=") == std::string::npos) own.push_back(argv[i]);
  }
  args.parse(static_cast<int>(own.size()), own.data());
  if (results.empty()) args.fail("--results DIR is required");
  try {
    const FamilySpec spec = loadFamilySpec(spec_path);
    TrainConfig config = loadTrainConfig(config_path);
    if (seed >= 0) config.setSeed(static_cast<std::uint64_t>(seed));
    if (threads > 0) config.setThreads(static_cast<int>(threads));
    config.validate();
    const CpgParams initial = initialGait(init, config.seed);
    FishSim sim(model);
    FamilyTrainer trainer(sim, spec, config, initial, results);
    std::printf("train_family: family %s, %zu sets, %d threads, seed %lu -> %s\n", spec.name.c_str(),
                spec.sets.size(), config.threads, static_cast<unsigned long>(config.seed), results.c_str());
    std::fflush(stdout);
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    auto progress = [&](int set, int sets, const TrainerProgress& p) {
      if (quiet) return;
      std::printf("[set %d/%d] [%s] phase %d/%d %-6s episode %4ld/%ld  score %+.4f  speed %.3f m/s  energy %6.2f J\n",
                  set + 1, sets, toString(p.phase->module), p.phase_index + 1, p.num_phases, p.phase->name.c_str(),
                  p.episode, p.total_episodes, p.score, p.speed_mps, p.energy_j);
      std::fflush(stdout);
    };
    const FamilyTrainResult r = trainer.run(progress, &g_stop);
    if (!r.complete) {
      std::printf("train_family: stopped; run the same command again to resume\n");
      return 3;
    }
    std::printf("train_family: done: %ld episodes, %.0f s of training; family file %s/family.yaml\n", r.episodes,
                r.wall_clock_s, results.c_str());
    std::ifstream summary(results + "/summary.json");
    std::cout << summary.rdbuf();
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "train_family: " << e.what() << "\n";
    return 1;
  }
}

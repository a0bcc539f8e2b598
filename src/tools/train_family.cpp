// The controller family: one CPG set per bearing of the family spec, each trained
// as train_asc trains a task (from rest at the origin to the set's target; retried with another seed
// when its best controller misses), then the family file the graph's cpg_global loads
// (results/family.yaml). Ctrl-C stops at the next generation or episode; the same command again
// resumes (finished sets are kept).
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "asc_fish/core/cpg/random_gait.h"
#include "asc_fish/core/training/family_trainer.h"
#include "asc_fish/core/training/train_tool.h"
#include "asc_fish/core/util/tool_args.h"

using namespace asc_fish;

namespace {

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
  std::string spec_path = std::string(ASC_FISH_SOURCE_DIR) + "/config/family.yaml";
  TrainToolFlags f;
  ToolArgs args("train_family", kUsage);
  f.addTo(args);
  args.texts({{"--family", &spec_path}});
  args.skipRosRemappings();  // train.launch task:=family starts it
  f.parse(args, argc, argv);
  try {
    const FamilySpec spec = loadFamilySpec(spec_path);
    TrainConfig config = f.loadConfig();
    config.validate();
    const CpgParams initial = initialGait(f.init, config.seed);
    FishSim sim(f.model);
    FamilyTrainer trainer(sim, spec, config, initial, f.results);
    std::printf("train_family: family %s, %zu sets, %d threads, seed %lu -> %s\n", spec.name.c_str(),
                spec.sets.size(), config.threads, static_cast<unsigned long>(config.seed), f.results.c_str());
    std::fflush(stdout);
    const FamilyTrainResult r = runPartTrainer(trainer, "set", f.quiet);
    if (!r.complete) return reportStopped("train_family");
    std::printf("train_family: done: %ld episodes, %.0f s of training; family file %s/family.yaml\n", r.episodes,
                r.wall_clock_s, f.results.c_str());
    printSummary(f.results);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "train_family: " << e.what() << "\n";
    return 1;
  }
}

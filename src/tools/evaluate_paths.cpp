// Paths by sub-goals, evaluated without ROS: a trained path folder on its own path, or N seeded
// random paths (or single targets), each trained by sub-goals (train_path's PathTrainer) and then
// run as the graph runs it (runPath). Prints per path: waypoints reached, success, the worst
// segment's final deviation, energy per metre, mux ticks rate-limited, training wall-clock; then the
// success rate and median [min, max] over the paths.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "asc_fish/core/cpg/random_gait.h"
#include "asc_fish/core/episode/path.h"
#include "asc_fish/core/training/path_trainer.h"
#include "asc_fish/core/training/train_tool.h"
#include "asc_fish/core/training/results_io.h"
#include "asc_fish/core/util/spread.h"
#include "asc_fish/core/util/tool_args.h"

using namespace asc_fish;
namespace fs = std::filesystem;

namespace {

const char* kUsage =
    "usage: evaluate_paths --results DIR                      a path results folder (train_path) on its path\n"
    "       evaluate_paths --random N --work DIR [--seed S] [--waypoints MIN,MAX] [--legs MIN,MAX]\n"
    "                      [--bearing DEG] [--turn DEG] [--reach M] [--config config/train.yaml]\n"
    "                      [--threads N] [--init hand|random|random:N|PARAMS.yaml] [--csv FILE] [--quiet]\n"
    "  --random N: N seeded random paths (path k of seed S depends on (S, k) only), each trained by\n"
    "      sub-goals in DIR/path_<k>/ (resumed when run again) and then run; --waypoints 1,1 gives\n"
    "      single targets (e.g. --waypoints 1,1 --legs 1.5,4 --bearing 180: the issue's random targets)\n"
    "  --init: every path's segment 0 starts from it (random: drawn with the training config's seed)\n"
    "  defaults: --seed 1 --waypoints 3,5 --legs 1.0,2.0 --bearing 0 --turn 90 --reach 0.2\n"
    "Exit status: 0 done, 1 an error (named), 2 a usage error.\n";

struct Row {
  std::string name;
  int waypoints = 0;
  PathRunResult run;
  double train_s = 0.0;
  std::string note;
};

std::vector<SegmentPolicy> policiesOf(const PathController& c, std::vector<std::unique_ptr<Compensator>>* keep) {
  std::vector<SegmentPolicy> p;
  for (const SegmentController& s : c.segments) {
    keep->push_back(s.policy_file.empty() ? nullptr : loadPolicyCompensator(s.policy_file));
    p.push_back({s.params, keep->back().get()});
  }
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string src = ASC_FISH_SOURCE_DIR;
  std::string results, work, config_path = src + "/config/train.yaml", csv, init = "hand";
  long random_n = -1, seed = 1, threads = -1;
  bool quiet = false;
  RandomPathOptions ro;
  // Read in the units of the command line, then put into the path options (degrees to radians).
  std::pair<double, double> waypoints{ro.waypoints_min, ro.waypoints_max}, legs{ro.leg_min, ro.leg_max};
  double bearing_deg = ro.first_bearing * 180.0 / M_PI, turn_deg = ro.max_turn * 180.0 / M_PI;
  ToolArgs args("evaluate_paths", kUsage);
  args.texts({{"--results", &results}, {"--work", &work}, {"--config", &config_path}, {"--csv", &csv}, {"--init", &init}});
  args.integers({{"--random", &random_n, 1}, {"--seed", &seed, 0}, {"--threads", &threads, 1}});
  args.ranges({{"--waypoints", &waypoints}, {"--legs", &legs}});
  args.numbers({{"--bearing", &bearing_deg}, {"--turn", &turn_deg}, {"--reach", &ro.reach_radius}});
  args.switches({{"--quiet", &quiet}});
  args.parse(argc, argv);
  ro.waypoints_min = static_cast<int>(waypoints.first);
  ro.waypoints_max = static_cast<int>(waypoints.second);
  std::tie(ro.leg_min, ro.leg_max) = legs;
  ro.first_bearing = bearing_deg * M_PI / 180.0;
  ro.max_turn = turn_deg * M_PI / 180.0;
  if (results.empty() == (random_n < 0)) args.fail("give --results DIR or --random N");
  if (random_n >= 0 && work.empty()) args.fail("--random needs --work DIR");
  try {
    FishSim sim(defaultModelPath());
    std::vector<Row> rows;
    if (!results.empty()) {
      const PathController c = loadPathController(results);
      std::vector<std::unique_ptr<Compensator>> keep;
      Row r;
      r.name = c.path.name;
      r.waypoints = static_cast<int>(c.path.targets.size());
      r.run = runPath(sim, c.path, policiesOf(c, &keep), false);
      if (fs::exists(fs::path(results) / "summary.json")) {
        r.train_s = readSummaryJson(results)["wall_clock_s"].as<double>(0.0);
      }
      rows.push_back(r);
    } else {
      TrainConfig config = loadTrainConfig(config_path);
      overrideSeedAndThreads(config, -1, threads);  // --seed is the paths' seed, not the training's
      config.validate();
      const CpgParams initial = initialGait(init, config.seed);
      for (long k = 0; k < random_n; ++k) {
        const TaskSpec path = randomPath(ro, static_cast<std::uint64_t>(seed), static_cast<int>(k));
        const std::string dir = (fs::path(work) / ("path_" + std::to_string(k))).string();
        Row r;
        r.name = path.name;
        r.waypoints = static_cast<int>(path.targets.size());
        if (!quiet) {
          std::printf("evaluate_paths: path %ld/%ld %s:", k + 1, random_n, path.name.c_str());
          for (const auto& w : path.targets) std::printf(" (%.2f, %.2f)", w.x(), w.y());
          std::printf(" -> %s\n", dir.c_str());
          std::fflush(stdout);
        }
        PathTrainer trainer(sim, path, config, initial, dir);
        try {
          const PathTrainResult t = trainer.run();
          r.run = t.run;
          r.train_s = t.wall_clock_s;
        } catch (const PathTrainingError& e) {
          // The segments before the failed one were trained and hand over; the path is not reached.
          r.note = e.what();
          r.run.reached = fs::exists(fs::path(dir) / "summary.json") ? readSummaryJson(dir)["failed_segment"].as<int>(0) : 0;
          r.run.success = false;
          r.run.energy_per_m = std::numeric_limits<double>::quiet_NaN();
          r.run.max_deviation_pct = std::numeric_limits<double>::quiet_NaN();
        }
        rows.push_back(r);
      }
    }
    std::printf("%-14s %9s %7s %7s %12s %12s %12s %12s %10s\n", "path", "waypoints", "reached", "success", "max_dev_%",
                "energy_J/m", "rate_limited", "after_switch", "train_s");
    std::vector<double> dev, epm, train;
    int successes = 0;
    std::ostringstream out;
    out << "path,waypoints,reached,success,max_deviation_pct,energy_j,energy_per_m,rate_limited_ticks,rate_limited_after_switch,train_s\n";
    for (const Row& r : rows) {
      std::printf("%-14s %9d %7d %7s %12.2f %12.2f %12ld %12ld %10.0f%s%s\n", r.name.c_str(), r.waypoints, r.run.reached,
                  r.run.success ? "yes" : "no", r.run.max_deviation_pct, r.run.energy_per_m, r.run.rate_limited_ticks,
                  r.run.rate_limited_after_switch, r.train_s, r.note.empty() ? "" : "  ", r.note.c_str());
      out << r.name << "," << r.waypoints << "," << r.run.reached << "," << (r.run.success ? 1 : 0) << ","
          << r.run.max_deviation_pct << "," << r.run.energy_j << "," << r.run.energy_per_m << ","
          << r.run.rate_limited_ticks << "," << r.run.rate_limited_after_switch << "," << r.train_s << "\n";
      if (r.run.success) {
        ++successes;
        dev.push_back(r.run.max_deviation_pct);
        epm.push_back(r.run.energy_per_m);
      }
      train.push_back(r.train_s);
    }
    std::printf("success %d/%zu (%.0f %%); over the successes: max deviation %s %%, energy per metre %s J/m; "
                "training wall-clock per path %s s\n",
                successes, rows.size(), 100.0 * successes / rows.size(), formatSpread(spreadOf(dev)).c_str(),
                formatSpread(spreadOf(epm)).c_str(), formatSpread(spreadOf(train)).c_str());
    if (!csv.empty()) std::ofstream(csv) << out.str();
  } catch (const std::exception& e) {
    std::cerr << "evaluate_paths: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

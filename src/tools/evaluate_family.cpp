// One controller family for any target and path (ROS-free): a family file
// (train_family), or a straight and a left-turn gait, the right side mirrored, blended by the bearing
// to the target (BearingFamily), no compensator, no retraining. Runs N seeded random targets from rest
// at the origin heading +x, or N seeded random paths (runFamilyPath: the bearing to the waypoint in
// force, the next one when it is reached), and prints success, deviation and energy per metre.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "asc_fish/core/episode/family_path.h"
#include "asc_fish/core/training/results_io.h"
#include "asc_fish/core/util/atomic_file.h"
#include "asc_fish/core/util/random.h"
#include "asc_fish/core/util/spread.h"
#include "asc_fish/core/util/tool_args.h"

using namespace asc_fish;
namespace fs = std::filesystem;

namespace {

const char* kUsage =
    "usage: evaluate_family (--family FAMILY.yaml | --straight CPG.yaml --left CPG.yaml [--saturation DEG])\n"
    "                       [--random N | --paths N] [--seed S] [--reach M] [--time-limit S]\n"
    "                       [--distance MIN,MAX] [--bearing DEG]                     (targets)\n"
    "                       [--waypoints MIN,MAX] [--legs MIN,MAX] [--turn DEG] [--retries K]\n"
    "                       [--trajectories DIR]                                     (paths)\n"
    "                       [--csv FILE] [--json FILE]\n"
    "  --random N: target k of seed S: distance uniform in MIN,MAX (default 1.5,4 m), bearing uniform in\n"
    "  +-DEG (default 180) from the start heading; success = reached before its finish line or --time-limit\n"
    "  --paths N: path k of seed S from rest at the origin heading +x: --waypoints (default 3,5), each\n"
    "  leg --legs m long (default 1.5,4), the first leg's bearing and every turn uniform in +-DEG\n"
    "  (--bearing, --turn, default 180); success = every waypoint reached; --time-limit per waypoint;\n"
    "  --retries K: a missed waypoint (finish line crossed outside --reach) is swum for again up to K\n"
    "  times from where it was missed (default 1, as fish_goal ~retries; 0: hand over at once)\n"
    "  --trajectories DIR writes DIR/path_<k>/path.yaml and trajectory.csv (scripts/analyze --results)\n"
    "  defaults: --random 100 --seed 1 --reach 0.1 --time-limit 60\n"
    "  --family: a family file (docs/formats.md, train_family writes it); or two gaits, --saturation\n"
    "  (default 30) the bearing at which the turn gait runs alone\n"
    "Exit status: 0 done, 1 an error (named), 2 a usage error.\n";

bool given(int argc, char** argv, const char* flag) {
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == flag) return true;
  }
  return false;
}

std::string spreadJson(const Spread& s) {
  return "{\"n\": " + std::to_string(s.n) + ", \"median\": " + jsonNumberOrNull(s.median) +
         ", \"min\": " + jsonNumberOrNull(s.min) + ", \"max\": " + jsonNumberOrNull(s.max) + "}";
}

// The segments that did not reach their waypoint and why (with --retries, a miss swum for again is
// listed too), and the waypoints never started.
std::string misses(const PathRunResult& r, std::size_t waypoints) {
  std::string s;
  for (std::size_t i = 0; i < r.segments.size(); ++i) {
    if (r.segments[i].success) continue;
    s += (s.empty() ? "" : " + ") + std::string("waypoint ") + std::to_string(r.segment_waypoint[i]) + " " +
         toString(r.segments[i].reason);
  }
  const std::size_t started = r.segment_waypoint.empty() ? 0 : r.segment_waypoint.back() + 1;
  if (!r.success && started < waypoints && r.reached < static_cast<int>(waypoints)) {
    s += (s.empty() ? "" : " + ") + std::string("waypoints from ") + std::to_string(started) + " not started";
  }
  return s;
}

struct Totals {
  std::vector<double> dev, epm, speed;
  int ok = 0;
};

void targets(const FishSim& sim, const BearingFamily& family, long n, long seed, std::pair<double, double> distance,
             double bearing_deg, double reach, double time_limit, std::ostringstream& csv, std::ostringstream& json,
             Totals& t) {
  Rng rng(static_cast<std::uint64_t>(seed) * 7919ULL + 3);
  csv << "k,x,y,distance_m,bearing_deg,success,reason,deviation_pct,energy_j,energy_per_m,duration_s\n";
  for (long k = 0; k < n; ++k) {
    const double d = rng.uniform(distance.first, distance.second);
    const double b = rng.uniform(-bearing_deg, bearing_deg) * M_PI / 180.0;
    TaskSpec task;
    task.name = "target" + std::to_string(k);
    task.targets = {Eigen::Vector2d(d * std::cos(b), d * std::sin(b))};
    task.reach_radius = reach;
    task.time_limit = time_limit;
    const EpisodeMetrics m = runFamilyPath(sim, family, task, false).segments.at(0);
    t.dev.push_back(m.deviation_pct);
    if (m.success) {
      ++t.ok;
      t.epm.push_back(m.energy_per_m);
      t.speed.push_back(m.speed_mps);
    }
    char line[256];
    std::snprintf(line, sizeof(line), "%ld,%.4f,%.4f,%.4f,%.2f,%d,%s,%.4f,%.4f,%.4f,%.2f\n", k, task.targets[0].x(),
                  task.targets[0].y(), d, b * 180.0 / M_PI, m.success ? 1 : 0, toString(m.reason), m.deviation_pct,
                  m.energy_j, m.energy_per_m, m.duration_s);
    csv << line;
    json << (k ? ", " : "") << "{\"k\": " << k << ", \"x\": " << jsonNumber(task.targets[0].x())
         << ", \"y\": " << jsonNumber(task.targets[0].y()) << ", \"success\": " << (m.success ? "true" : "false")
         << ", \"reason\": \"" << toString(m.reason) << "\", \"deviation_pct\": " << jsonNumberOrNull(m.deviation_pct)
         << ", \"energy_per_m\": " << jsonNumberOrNull(m.energy_per_m) << ", \"duration_s\": "
         << jsonNumber(m.duration_s) << "}";
  }
}

void paths(const FishSim& sim, const BearingFamily& family, long n, long seed, const RandomPathOptions& ro,
           int retries, const std::string& trajectories, std::ostringstream& csv, std::ostringstream& json, Totals& t) {
  std::printf("%-12s %9s %7s %7s %10s %10s %10s  %s\n", "path", "waypoints", "reached", "success", "max_dev_%",
              "energy_J/m", "duration_s", "misses");
  csv << "k,waypoints,reached,success,misses,max_deviation_pct,energy_j,energy_per_m,duration_s,points\n";
  for (long k = 0; k < n; ++k) {
    const TaskSpec path = randomPath(ro, static_cast<std::uint64_t>(seed), static_cast<int>(k));
    const PathRunResult r = runFamilyPath(sim, family, path, !trajectories.empty(), retries);
    const std::string miss = misses(r, path.targets.size());
    std::ostringstream points;
    for (std::size_t i = 0; i < path.targets.size(); ++i) {
      points << (i ? " " : "") << path.targets[i].x() << ";" << path.targets[i].y();
    }
    std::printf("%-12s %9zu %7d %7s %10.2f %10.2f %10.1f  %s\n", path.name.c_str(), path.targets.size(), r.reached,
                r.success ? "yes" : "no", r.max_deviation_pct, r.energy_per_m, r.duration_s, miss.c_str());
    csv << k << "," << path.targets.size() << "," << r.reached << "," << (r.success ? 1 : 0) << "," << miss << ","
        << r.max_deviation_pct << "," << r.energy_j << "," << r.energy_per_m << "," << r.duration_s << ","
        << points.str() << "\n";
    json << (k ? ", " : "") << "{\"k\": " << k << ", \"waypoints\": " << path.targets.size()
         << ", \"reached\": " << r.reached << ", \"success\": " << (r.success ? "true" : "false")
         << ", \"misses\": \"" << miss << "\", \"max_deviation_pct\": " << jsonNumberOrNull(r.max_deviation_pct)
         << ", \"energy_per_m\": " << jsonNumberOrNull(r.energy_per_m) << ", \"duration_s\": "
         << jsonNumber(r.duration_s) << "}";
    t.dev.push_back(r.max_deviation_pct);
    if (r.success) {
      ++t.ok;
      t.epm.push_back(r.energy_per_m);
      t.speed.push_back(r.progress_m / r.duration_s);
    }
    if (!trajectories.empty()) {
      const fs::path dir = fs::path(trajectories) / ("path_" + std::to_string(k));
      fs::create_directories(dir);
      writeFileAtomically((dir / "path.yaml").string(), taskSpecToYaml(path));
      writeTrajectoryCsv((dir / "trajectory.csv").string(), r.trajectory);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string family_file, straight, left, csv_file, json_file, trajectories;
  long n = 100, n_paths = -1, seed = 1, retries = 1;  // fish_goal's ~retries default
  double sat_deg = 30.0, bearing_deg = 180.0, reach = 0.1, time_limit = 60.0, turn_deg = 180.0;
  std::pair<double, double> distance{1.5, 4.0}, waypoints{3, 5}, legs{1.5, 4.0};
  ToolArgs args("evaluate_family", kUsage);
  args.texts({{"--family", &family_file}, {"--straight", &straight}, {"--left", &left}, {"--csv", &csv_file},
              {"--json", &json_file}, {"--trajectories", &trajectories}});
  args.integers({{"--random", &n, 1}, {"--paths", &n_paths, 1}, {"--seed", &seed, 0},
                 {"--retries", &retries, 0, 10}});
  args.numbers({{"--saturation", &sat_deg}, {"--bearing", &bearing_deg}, {"--reach", &reach},
                {"--time-limit", &time_limit}, {"--turn", &turn_deg}});
  args.ranges({{"--distance", &distance}, {"--waypoints", &waypoints}, {"--legs", &legs}});
  args.parse(argc, argv);
  if (family_file.empty() == (straight.empty() || left.empty())) {
    args.fail("give --family FILE, or --straight and --left (not both)");
  }
  const bool path_mode = n_paths > 0;
  for (const char* f : path_mode ? std::vector<const char*>{"--random", "--distance"}
                                 : std::vector<const char*>{"--waypoints", "--legs", "--turn", "--retries", "--trajectories"}) {
    if (given(argc, argv, f)) args.fail(std::string(f) + (path_mode ? " is for targets (--random), not --paths" : " is for --paths"));
  }
  RandomPathOptions ro = familyRandomPathOptions();
  if (path_mode) {
    if (waypoints.first != std::floor(waypoints.first) || waypoints.second != std::floor(waypoints.second)) {
      args.fail("--waypoints needs whole numbers MIN,MAX");
    }
    ro.waypoints_min = static_cast<int>(waypoints.first);
    ro.waypoints_max = static_cast<int>(waypoints.second);
    std::tie(ro.leg_min, ro.leg_max) = legs;
    ro.first_bearing = bearing_deg * M_PI / 180.0;
    ro.max_turn = turn_deg * M_PI / 180.0;
    ro.reach_radius = reach;
    ro.time_limit = time_limit;
    try {
      validateRandomPathOptions(ro);
    } catch (const std::invalid_argument& e) {
      args.fail(e.what());
    }
  } else if (!(distance.first > reach)) {
    args.fail("need --reach < MIN of --distance");
  }
  try {
    const BearingFamily family = family_file.empty()
                                     ? twoSetFamily(loadCpgParams(straight), loadCpgParams(left), sat_deg * M_PI / 180.0)
                                     : loadBearingFamily(family_file);
    FishSim sim(defaultModelPath());
    std::ostringstream csv, rows;
    Totals t;
    const long count = path_mode ? n_paths : n;
    if (path_mode) {
      paths(sim, family, count, seed, ro, static_cast<int>(retries), trajectories, csv, rows, t);
      std::printf("evaluate_family: %ld random paths (seed %ld, %d-%d waypoints, legs %.2f-%.2f m, bearing +-%.0f deg, "
                  "turn +-%.0f deg, reach %.2f m, retries %ld): success (every waypoint reached) %d/%ld (%.0f %%)\n  max deviation "
                  "(all) %s %%; over the successes: energy per metre %s J/m, speed %s m/s\n",
                  count, seed, ro.waypoints_min, ro.waypoints_max, ro.leg_min, ro.leg_max, bearing_deg, turn_deg, reach, retries,
                  t.ok, count, 100.0 * t.ok / count, formatSpread(spreadOf(t.dev)).c_str(),
                  formatSpread(spreadOf(t.epm)).c_str(), formatSpread(spreadOf(t.speed)).c_str());
    } else {
      targets(sim, family, count, seed, distance, bearing_deg, reach, time_limit, csv, rows, t);
      std::printf("evaluate_family: %ld random targets (seed %ld, %.2f-%.2f m, bearing +-%.0f deg, reach %.2f m): "
                  "success %d/%ld (%.0f %%)\n  deviation (all) %s %%; over the successes: energy per metre %s J/m, "
                  "speed %s m/s\n",
                  count, seed, distance.first, distance.second, bearing_deg, reach, t.ok, count, 100.0 * t.ok / count,
                  formatSpread(spreadOf(t.dev)).c_str(), formatSpread(spreadOf(t.epm)).c_str(),
                  formatSpread(spreadOf(t.speed)).c_str());
    }
    if (!csv_file.empty()) writeFileAtomically(csv_file, csv.str());
    if (!json_file.empty()) {
      std::ostringstream j;
      j << "{\"mode\": \"" << (path_mode ? "paths" : "targets") << "\", \"seed\": " << seed << ", \"n\": " << count
        << ", \"successes\": " << t.ok << ", \"success_rate\": " << jsonNumber(double(t.ok) / count)
        << ", \"deviation_pct\": " << spreadJson(spreadOf(t.dev)) << ", \"energy_per_m\": "
        << spreadJson(spreadOf(t.epm)) << ", \"rows\": [" << rows.str() << "]}\n";
      writeFileAtomically(json_file, j.str());
    }
  } catch (const std::exception& e) {
    std::cerr << "evaluate_family: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

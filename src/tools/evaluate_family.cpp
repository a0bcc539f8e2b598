// One controller family for any target (issue 16 part 2, ROS-free): a family file (train_family), or
// a straight and a left-turn gait, the right side mirrored, blended by the bearing to the target
// (BearingFamily), no compensator, no retraining. Runs N seeded random targets from rest at the
// origin heading +x and prints success, deviation and energy per metre.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "asc_fish/core/cpg/bearing_family.h"
#include "asc_fish/core/episode/rollout.h"
#include "asc_fish/core/learning/compensator_observation.h"
#include "asc_fish/core/util/random.h"
#include "asc_fish/core/util/spread.h"
#include "asc_fish/core/util/tool_args.h"

using namespace asc_fish;

namespace {

const char* kUsage =
    "usage: evaluate_family (--family FAMILY.yaml | --straight CPG.yaml --left CPG.yaml [--saturation DEG])\n"
    "                       [--random N] [--seed S]\n"
    "                       [--distance MIN,MAX] [--bearing DEG] [--reach M] [--time-limit S] [--csv FILE]\n"
    "  target k of seed S: distance uniform in MIN,MAX (default 1.5,4 m), bearing uniform in +-DEG\n"
    "  (default 180) from the start heading; defaults --random 100 --seed 1 --reach 0.1 --time-limit 60\n"
    "  --family: a family file (docs/formats.md, train_family writes it); or two gaits, --saturation\n"
    "  (default 30) the bearing at which the turn gait runs alone\n"
    "Exit status: 0 done, 1 an error (named), 2 a usage error.\n";

}  // namespace

int main(int argc, char** argv) {
  std::string family_file, straight, left, csv;
  long n = 100, seed = 1;
  double sat_deg = 30.0, bearing_deg = 180.0, reach = 0.1, time_limit = 60.0;
  std::pair<double, double> distance{1.5, 4.0};
  ToolArgs args("evaluate_family", kUsage);
  args.texts({{"--family", &family_file}, {"--straight", &straight}, {"--left", &left}, {"--csv", &csv}});
  args.integers({{"--random", &n, 1}, {"--seed", &seed, 0}});
  args.numbers({{"--saturation", &sat_deg}, {"--bearing", &bearing_deg}, {"--reach", &reach},
                {"--time-limit", &time_limit}});
  args.ranges({{"--distance", &distance}});
  args.parse(argc, argv);
  const double dmin = distance.first, dmax = distance.second;
  if (family_file.empty() == (straight.empty() || left.empty())) {
    args.fail("give --family FILE, or --straight and --left (not both)");
  }
  if (!(dmin > reach)) args.fail("need reach < MIN of --distance");
  try {
    const BearingFamily family = family_file.empty()
                                     ? twoSetFamily(loadCpgParams(straight), loadCpgParams(left), sat_deg * M_PI / 180.0)
                                     : loadBearingFamily(family_file);
    FishSim sim(defaultModelPath());
    Rng rng(static_cast<std::uint64_t>(seed) * 7919ULL + 3);
    std::vector<double> dev_all, epm, speed;
    int ok = 0;
    std::string rows = "k,x,y,distance_m,bearing_deg,success,reason,deviation_pct,energy_j,energy_per_m,duration_s\n";
    for (long k = 0; k < n; ++k) {
      const double d = rng.uniform(dmin, dmax), b = rng.uniform(-bearing_deg, bearing_deg) * M_PI / 180.0;
      TaskSpec task;
      task.name = "target" + std::to_string(k);
      task.targets = {Eigen::Vector2d(d * std::cos(b), d * std::sin(b))};
      task.reach_radius = reach;
      task.time_limit = time_limit;
      Rollout rollout(sim, task);
      Rollout::Options o;
      o.cpg_params = [&](const FishState& s, const Eigen::Vector2d& target) -> std::optional<CpgParams> {
        return family.at(headingError(s.pose, target));
      };
      const EpisodeMetrics m = rollout.run(family.sets[0].params, o).metrics;
      dev_all.push_back(m.deviation_pct);
      if (m.success) {
        ++ok;
        epm.push_back(m.energy_per_m);
        speed.push_back(m.speed_mps);
      }
      char line[256];
      std::snprintf(line, sizeof(line), "%ld,%.4f,%.4f,%.4f,%.2f,%d,%s,%.4f,%.4f,%.4f,%.2f\n", k, task.targets[0].x(),
                    task.targets[0].y(), d, b * 180.0 / M_PI, m.success ? 1 : 0, toString(m.reason), m.deviation_pct,
                    m.energy_j, m.energy_per_m, m.duration_s);
      rows += line;
    }
    std::printf("evaluate_family: %ld random targets (seed %ld, %.2f-%.2f m, bearing +-%.0f deg, reach %.2f m): "
                "success %d/%ld (%.0f %%)\n  deviation (all) %s %%; over the successes: energy per metre %s J/m, "
                "speed %s m/s\n",
                n, seed, dmin, dmax, bearing_deg, reach, ok, n, 100.0 * ok / n,
                formatSpread(spreadOf(dev_all)).c_str(), formatSpread(spreadOf(epm)).c_str(),
                formatSpread(spreadOf(speed)).c_str());
    if (!csv.empty()) std::ofstream(csv) << rows;
  } catch (const std::exception& e) {
    std::cerr << "evaluate_family: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

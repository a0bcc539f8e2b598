// optimize_cpg: the global module's offline phase. Runs the Evolution Strategy on the 16 CPG
// parameters with in-process rollouts of a task and writes the best parameters as the YAML that
// cpg_global loads (--params_file). See docs/cpg_es.md.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <mutex>
#include <random>
#include <string>
#include <vector>

#include "asc_fish/core/cpg/cpg_params.h"
#include "asc_fish/core/cpg/evolution_strategy.h"
#include "asc_fish/core/sim/fish_sim.h"
#include "asc_fish/core/episode/rollout.h"
#include "asc_fish/core/episode/task.h"
#include "asc_fish/core/util/tool_args.h"

using namespace asc_fish;

namespace {

const char* kUsage =
    "usage: optimize_cpg --task TASK.yaml --out PARAMS.yaml [--init PARAMS.yaml|random]\n"
    "                    [--seed N] [--generations N] [--population N (even)] [--threads N]\n"
    "                    [--sigma S] [--lr L] [--model MODEL.xml] [--trajectory-prefix P]\n"
    "Runs the Evolution Strategy on the 16 CPG parameters in process and writes the best as the\n"
    "YAML that cpg_global loads.\n"
    "  --generations N  ES generations (default 50); --population N: perturbations per generation\n"
    "                   (default 16); --threads N (default 1); --seed N (default 1)\n"
    "  --init       initial CPG parameters (default config/cpg_hand_gait.yaml), or 'random':\n"
    "               uniform in the parameter box, drawn from --seed\n"
    "  --sigma      ES perturbation, fraction of each parameter's half range (default 0.03)\n"
    "  --lr         Adam step, same units (default 0.02)\n"
    "  --trajectory-prefix P  also writes P_initial.csv and P_final.csv (docs/formats.md)\n";

struct Args {
  std::string task, out, init = std::string(ASC_FISH_SOURCE_DIR) + "/config/cpg_hand_gait.yaml";
  std::string model = defaultModelPath(), trajectory_prefix;
  std::uint64_t seed = 1;
  int generations = 50, population = 16, threads = 1;
  double sigma = 0.03, lr = 0.02;
};

Args parse(int argc, char** argv) {
  Args a;
  long seed = 1, generations = a.generations, population = a.population, threads = a.threads;
  ToolArgs args("optimize_cpg", kUsage);
  args.texts({{"--task", &a.task}, {"--out", &a.out}, {"--init", &a.init}, {"--model", &a.model},
              {"--trajectory-prefix", &a.trajectory_prefix}});
  args.integers({{"--seed", &seed, 0, 1L << 62}, {"--generations", &generations, 0, 100000},
                 {"--population", &population, 2, 10000}, {"--threads", &threads, 1, 256}});
  args.numbers({{"--sigma", &a.sigma, 1e-9, 1.0}, {"--lr", &a.lr, 1e-9, 1.0}});  // > 0: a zero step never moves
  args.parse(argc, argv);
  if (a.task.empty()) args.fail("--task is required");
  if (a.out.empty()) args.fail("--out is required");
  if (population % 2 != 0) args.fail("--population = " + std::to_string(population) + " must be even (mirrored pairs)");
  a.seed = static_cast<std::uint64_t>(seed);
  a.generations = static_cast<int>(generations);
  a.population = static_cast<int>(population);
  a.threads = static_cast<int>(threads);
  return a;
}

CpgParams randomParams(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const CpgVector& lo = CpgParams::lowerBounds();
  const CpgVector& hi = CpgParams::upperBounds();
  CpgVector v;
  for (int i = 0; i < kNumCpgParams; ++i) {
    const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
    v(i) = lo(i) + u * (hi(i) - lo(i));
  }
  return CpgParams::fromVector(v);
}

void printMetrics(const char* label, const EpisodeMetrics& m) {
  std::printf("%s: %s\n", label, m.summary().c_str());
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = parse(argc, argv);
  try {
    const TaskSpec task = loadTaskSpec(args.task);
    const CpgParams init = args.init == "random" ? randomParams(args.seed) : loadCpgParams(args.init);
    const FishSim prototype(args.model);
    std::vector<Rollout> workers;
    for (int w = 0; w < args.threads; ++w) workers.emplace_back(prototype, task);

    Rollout::Options record;
    record.record_trajectory = !args.trajectory_prefix.empty();
    const RolloutResult before = workers[0].run(init, record);
    std::printf("task %s (%s), init %s, seed %llu, %d generations x (%d + 1) episodes, %d threads\n",
                task.name.c_str(), args.task.c_str(), args.init.c_str(),
                static_cast<unsigned long long>(args.seed), args.generations, args.population, args.threads);
    printMetrics("initial", before.metrics);

    EvolutionStrategy::Options o;
    o.population = args.population;
    o.sigma = args.sigma;
    o.learning_rate = args.lr;
    o.seed = args.seed;
    o.threads = args.threads;
    o.evaluate_mean = true;
    EvolutionStrategy es(init.toVector(), CpgParams::lowerBounds(), CpgParams::upperBounds(), o);

    std::mutex mutex;
    std::map<std::uint64_t, EpisodeMetrics> byIndex;  // only the means' episodes, for the log
    const auto t0 = std::chrono::steady_clock::now();
    const auto fitness = [&](const Eigen::VectorXd& x, std::uint64_t index, int worker) {
      const EpisodeMetrics m = workers[worker].run(CpgParams::fromVector(x)).metrics;
      std::lock_guard<std::mutex> lock(mutex);
      byIndex[index] = m;
      return m.score;
    };
    const auto progress = [&](const EvolutionStrategy::GenerationStats& s) {
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double eta = elapsed / s.generation * (args.generations - s.generation);
      EpisodeMetrics mean;
      {
        std::lock_guard<std::mutex> lock(mutex);
        mean = byIndex[s.evaluations - 1];  // the mean is the generation's last evaluation
        byIndex.clear();
      }
      std::printf("gen %3d/%d  best %.4f  pop-mean %.4f  | mean params: score %.4f speed %.4f m/s energy %.2f J"
                  " dev %.1f %%  | episodes %llu  %.1f s, ETA %.1f s\n",
                  s.generation, args.generations, s.best_fitness, s.mean_fitness, s.mean_params_fitness,
                  mean.speed_mps, mean.energy_j, mean.deviation_pct,
                  static_cast<unsigned long long>(s.evaluations + 1), elapsed, eta);
      std::fflush(stdout);
    };
    const Eigen::VectorXd best = es.optimize(fitness, args.generations, progress);
    const CpgParams result = CpgParams::fromVector(best);

    const RolloutResult after = workers[0].run(result, record);
    const std::uint64_t episodes = es.evaluations() + 1;  // + the initial evaluation
    printMetrics("initial", before.metrics);
    printMetrics("final  ", after.metrics);
    std::printf("episodes: %llu\n", static_cast<unsigned long long>(episodes));

    char comment[512];
    std::snprintf(comment, sizeof(comment),
                  "optimize_cpg --task %s --init %s --seed %llu --generations %d --population %d\n"
                  "score %.4f, speed %.4f m/s, energy %.3f J, deviation %.2f %%, success %d, %llu episodes",
                  args.task.c_str(), args.init.c_str(), static_cast<unsigned long long>(args.seed),
                  args.generations, args.population, after.metrics.score, after.metrics.speed_mps,
                  after.metrics.energy_j, after.metrics.deviation_pct, after.metrics.success ? 1 : 0,
                  static_cast<unsigned long long>(episodes));
    saveCpgParams(args.out, result, comment);
    std::printf("wrote %s\n", args.out.c_str());
    if (!args.trajectory_prefix.empty()) {
      writeTrajectoryCsv(args.trajectory_prefix + "_initial.csv", before.trajectory);
      writeTrajectoryCsv(args.trajectory_prefix + "_final.csv", after.trajectory);
    }
  } catch (const std::exception& e) {
    std::cerr << "optimize_cpg: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

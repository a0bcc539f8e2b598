// ES fitness throughput: episodes of the real fish evaluated per second, 1 vs 2 threads.
// One iteration is one ES generation (population 16 + the mean = 17 episodes) of a 5 s task-1
// episode (250 control ticks, 1250 MuJoCo steps) from the hand gait. Run:
//   es_bench --benchmark_counters_tabular=true
// and read items_per_second (episodes/s); the 2-thread figure over the 1-thread one is the speed-up.
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "asc_fish/core/cpg/evolution_strategy.h"
#include "asc_fish/core/episode/rollout.h"

namespace asc_fish {
namespace {

void BM_EsGenerationEpisodes(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  TaskSpec task = loadTaskSpec(std::string(ASC_FISH_SOURCE_DIR) + "/config/task1.yaml");
  task.time_limit = 5.0;
  const CpgParams init = loadCpgParams(std::string(ASC_FISH_SOURCE_DIR) + "/config/cpg_hand_gait.yaml");
  const FishSim prototype(defaultModelPath());
  std::vector<std::unique_ptr<Rollout>> workers;
  for (int w = 0; w < threads; ++w) workers.push_back(std::make_unique<Rollout>(prototype, task));
  EvolutionStrategy::Options o;
  o.population = 16;
  o.threads = threads;
  EvolutionStrategy es(init.toVector(), CpgParams::lowerBounds(), CpgParams::upperBounds(), o);
  const auto fitness = [&](const Eigen::VectorXd& x, std::uint64_t, int worker) {
    return workers[worker]->run(CpgParams::fromVector(x)).metrics.score;
  };
  for (auto _ : state) es.optimize(fitness, 1);
  state.SetItemsProcessed(static_cast<int64_t>(es.evaluations()));
  state.counters["threads"] = threads;
}
BENCHMARK(BM_EsGenerationEpisodes)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond)->MinTime(3.0);

}  // namespace
}  // namespace asc_fish

BENCHMARK_MAIN();

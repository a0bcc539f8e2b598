// The cost of the FishSim wrapper over bare MuJoCo: one control period (all substeps) of the fish
// on the hand gait, through FishSim::step and through mj_step on the same model.
#include <benchmark/benchmark.h>

#include "asc_fish/core/sim/fish_sim.h"
#include "asc_fish/core/cpg/travelling_wave.h"

using namespace asc_fish;

static void BM_BareMjStep(benchmark::State& state) {
  FishSim owner(defaultModelPath());
  const mjModel* m = owner.model();
  mjData* d = mj_makeData(m);
  const TravellingWave gait = handGait();
  const int substeps = owner.substeps();
  for (auto _ : state) {
    const JointVector cmd = gait.at(d->time);
    for (int i = 0; i < kNumJoints; ++i) d->ctrl[i] = cmd[i];
    for (int s = 0; s < substeps; ++s) mj_step(m, d);
    if (d->time > 60.0) mj_resetData(m, d);
    benchmark::DoNotOptimize(d->qpos[0]);
  }
  state.counters["mj_steps/s"] = benchmark::Counter(static_cast<double>(state.iterations()) * substeps,
                                                    benchmark::Counter::kIsRate);
  mj_deleteData(d);
}
BENCHMARK(BM_BareMjStep)->Unit(benchmark::kMicrosecond);

static void BM_FishSimStep(benchmark::State& state) {
  FishSim sim(defaultModelPath());
  const TravellingWave gait = handGait();
  for (auto _ : state) {
    benchmark::DoNotOptimize(sim.step(gait.at(sim.time())));
    if (sim.time() > 60.0) sim.reset();
  }
  state.counters["mj_steps/s"] = benchmark::Counter(static_cast<double>(state.iterations()) * sim.substeps(),
                                                    benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FishSimStep)->Unit(benchmark::kMicrosecond);

static void BM_FishSimObserve(benchmark::State& state) {
  FishSim sim(defaultModelPath());
  sim.step(handGait().at(0.0));
  for (auto _ : state) benchmark::DoNotOptimize(sim.observe());
}
BENCHMARK(BM_FishSimObserve);

BENCHMARK_MAIN();

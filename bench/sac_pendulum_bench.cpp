// A whole SAC training on the pendulum in RLtools' configuration of its Pendulum-v1 SAC benchmark,
// so the two can be compared end to end: 10 000 environment steps with one gradient step each from
// step 100 (the first 100 actions uniform: update_after = random_steps = 100), two hidden layers of
// 64 (ReLU, as RLtools; /tanh: the compensator's activation), batch 100, lr 1e-3 (actor, critics, temperature), gamma 0.99, tau 0.005, a replay
// buffer that holds the whole run. The time covers everything: the environment, acting, storing
// and the 9 900 gradient steps. The returned counter `return` is the mean return of the training
// episodes of the last fifth (a random policy scores about -1200), so a fast run that stopped
// learning shows.
//
//   sac_pendulum_bench --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include <string>

#include "asc_fish/core/learning/sac.h"
#include "asc_fish/core/learning/small_gemm.h"
#include "support/pendulum.h"

namespace {

asc_fish::CompensatorConfig rltoolsPendulumConfig(std::uint64_t seed, const std::string& activation) {
  asc_fish::CompensatorConfig c;
  c.algorithm = "sac";
  c.obs_dim = asc_fish::Pendulum::kObsDim;
  c.act_dim = 1;
  c.hidden_sizes = {64, 64};
  c.activation = activation;
  c.action_scale = asc_fish::Pendulum::kMaxTorque;
  c.lr = 1e-3;
  c.batch_size = 100;
  c.update_after = 100;
  c.random_steps = 100;
  c.buffer_capacity = 10000;
  c.seed = seed;
  return c;
}

void BM_SacPendulumTraining(benchmark::State& state, const std::string& activation) {
  const long steps = state.range(0);
  std::uint64_t seed = 1;
  double last_return = 0.0;
  for (auto _ : state) {
    asc_fish::Sac sac(rltoolsPendulumConfig(seed, activation));
    last_return = asc_fish::trainOnPendulum(sac, steps, seed);
    benchmark::DoNotOptimize(last_return);
    ++seed;
  }
  state.counters["return"] = last_return;
  state.SetLabel(asc_fish::gemmKernel() == asc_fish::GemmKernel::kAvx512 ? "avx512 kernel" : "portable kernel");
  state.counters["env_steps_per_s"] = benchmark::Counter(
      static_cast<double>(steps) * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_SacPendulumTraining, relu, std::string("relu"))
    ->Arg(10000)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SacPendulumTraining, tanh, std::string("tanh"))
    ->Arg(10000)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

// SAC gradient steps per second at the fish's sizes (batch 256, 2 x 32 tanh, the compensator's 18
// observations, 4 actions), and the step's floating-point throughput against a bare Eigen product
// of the step's typical shape (32x32 by 32x256, float as the learner), the practical limit here.
//
// FLOPs are counted analytically from the layer sizes: matrix products only (a multiply-add is 2),
// elementwise work (tanh, Adam, the log-probability) is not counted, so the figure is a lower bound.
// Per step: forwards of the actor on s' and s and of the critics on (s', a'), (s, a), (s, a~)
// (2 actor + 6 critic forwards); backwards of the two critics for their parameters (weight gradients
// of every layer, input gradients of the hidden layers), of the two critics for the action only
// (input gradients of every layer), and of the actor for its parameters.
//
// The peer, the same step in PyTorch on one thread:
//   /usr/bin/python3 /work/shared/peers/sac_torch_update.py 18 4 256 5
#include <benchmark/benchmark.h>

#include <Eigen/Core>

#include "asc_fish/core/learning/compensator_observation.h"
#include "asc_fish/core/learning/sac.h"
#include "asc_fish/core/learning/small_gemm.h"

namespace {

using asc_fish::CompensatorConfig;
using asc_fish::Mlp;

double sacStepFlops(int obs, int act, const std::vector<int>& hidden, int batch) {
  const Mlp<float> actor(obs, hidden, 2 * act);
  const Mlp<float> critic(obs + act, hidden, 1);
  const double fa = actor.forwardFlops(batch);
  const double fq = critic.forwardFlops(batch);
  return 2 * fa + 6 * fq                        // forwards
         + 2 * critic.backwardFlops(batch, false)  // critic loss, parameter gradients
         + 2 * fq                                  // actor loss, gradient to the action through Q
         + actor.backwardFlops(batch, false);      // actor parameter gradient
}

void BM_SacGradientStep(benchmark::State& state) {
  CompensatorConfig c;
  c.algorithm = "sac";
  c.obs_dim = asc_fish::kCompensatorObsDim;
  c.act_dim = asc_fish::kNumJoints;
  c.hidden_sizes = {32, 32};
  c.batch_size = static_cast<int>(state.range(0));
  c.update_after = 0;
  c.buffer_capacity = 100000;
  asc_fish::Sac sac(c);
  asc_fish::Rng rng(1);
  Eigen::VectorXd o(c.obs_dim), o2(c.obs_dim), a(c.act_dim);
  for (int i = 0; i < 100000; ++i) {
    for (int k = 0; k < c.obs_dim; ++k) {
      o[k] = rng.normal();
      o2[k] = rng.normal();
    }
    for (int k = 0; k < c.act_dim; ++k) a[k] = c.action_scale * rng.uniform(-1, 1);
    sac.observe(o, a, rng.normal(), o2, false);
  }
  for (int i = 0; i < 50; ++i) sac.update();  // warm the workspaces, as the peer does
  for (auto _ : state) {
    benchmark::DoNotOptimize(sac.update());
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(asc_fish::gemmKernel() == asc_fish::GemmKernel::kAvx512 ? "avx512 kernel" : "portable kernel");
  const double flops = sacStepFlops(c.obs_dim, c.act_dim, c.hidden_sizes, c.batch_size);
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                     benchmark::Counter::kIsRate);
  state.counters["FLOP_per_s"] = benchmark::Counter(flops * static_cast<double>(state.iterations()),
                                                    benchmark::Counter::kIsRate);
  state.counters["FLOP_per_step"] = flops;
}
BENCHMARK(BM_SacGradientStep)->Arg(256)->Unit(benchmark::kMicrosecond);

template <typename S>
void BM_EigenMatmul(benchmark::State& state) {
  using M = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
  const M w = M::Random(32, 32);
  const M x = M::Random(32, 256);
  M y(32, 256);
  for (auto _ : state) {
    y.noalias() = w * x;
    benchmark::DoNotOptimize(y.data());
    benchmark::ClobberMemory();
  }
  state.counters["FLOP_per_s"] = benchmark::Counter(
      2.0 * 32 * 32 * 256 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK_TEMPLATE(BM_EigenMatmul, float)->Name("BM_EigenMatmul_32x32_by_32x256_float");
BENCHMARK_TEMPLATE(BM_EigenMatmul, double)->Name("BM_EigenMatmul_32x32_by_32x256_double");

// The same product through smallGemm (the layers' kernel: AVX-512 where the CPU has it, unless
// ASC_FISH_NO_AVX512 is set; the label says which), so the step is also compared with what its own
// kernel reaches on that shape.
void BM_SmallGemm(benchmark::State& state) {
  const Eigen::MatrixXf w = Eigen::MatrixXf::Random(32, 32);
  const Eigen::MatrixXf x = Eigen::MatrixXf::Random(32, 256);
  Eigen::MatrixXf y(32, 256);
  for (auto _ : state) {
    asc_fish::smallGemm<float>(32, 256, 32, w.data(), 32, x.data(), 1, 32, y.data(), 32, false, nullptr);
    benchmark::DoNotOptimize(y.data());
    benchmark::ClobberMemory();
  }
  state.SetLabel(asc_fish::gemmKernel() == asc_fish::GemmKernel::kAvx512 ? "avx512 kernel" : "portable kernel");
  state.counters["FLOP_per_s"] = benchmark::Counter(
      2.0 * 32 * 32 * 256 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SmallGemm)->Name("BM_SmallGemm_32x32_by_32x256_float");

}  // namespace

BENCHMARK_MAIN();

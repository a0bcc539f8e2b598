// A user's program built with its own flags against the core: it constructs the core's classes in
// its own memory (a Sac, a HopfCpg, a ServoMux, whose sizes depend on Eigen's alignment of
// JointVector: 304 vs 320 and 640 vs 768 bytes with and without -mavx2) and trains SAC on the
// pendulum. Without the package's exported flags the library writes past the program's objects.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "asc_fish/core/cpg/hopf_cpg.h"
#include "support/pendulum.h"
#include "asc_fish/core/learning/sac.h"
#include "asc_fish/core/servo/servo_mux.h"

int main() {
  asc_fish::CompensatorConfig c;
  c.obs_dim = asc_fish::Pendulum::kObsDim;
  c.act_dim = 1;
  c.action_scale = asc_fish::Pendulum::kMaxTorque;
  c.update_after = 100;
  c.batch_size = 32;
  asc_fish::SacT<float> sac(c);
  const double ret = asc_fish::trainOnPendulum(sac, 600, 1);
  const double eval = asc_fish::evaluateOnPendulum(sac, 1, 2);

  asc_fish::HopfCpg cpg;
  asc_fish::ServoMux mux{asc_fish::ServoMuxConfig{}};
  const std::vector<std::string> names{"joint1", "joint2", "joint3", "joint4"};
  bool ok = std::isfinite(ret) && std::isfinite(eval);
  for (int k = 1; k <= 200; ++k) {
    cpg.step(0.02);
    const asc_fish::JointVector q = cpg.output();
    mux.submitCpg(names, std::vector<double>(q.data(), q.data() + 4), 0.02 * k);
    const asc_fish::MuxOutput out = mux.update(0.02 * k);
    for (int j = 0; j < 4; ++j) ok = ok && std::isfinite(out.position[j]) && std::abs(out.position[j]) <= 0.8727;
  }
  std::printf("downstream: trained 600 steps, return %.1f, evaluation %.1f; cpg + mux 200 ticks %s\n", ret, eval,
              ok ? "in limits" : "WRONG");
  return ok ? 0 : 1;
}

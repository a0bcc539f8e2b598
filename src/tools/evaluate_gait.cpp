// evaluate_gait: the trainer's own numbers for one episode. Runs one in-process core Rollout of a task
// with CPG parameters (and optionally a compensator policy acting with its mean, as
// AscTrainer::evaluate does) and prints its EpisodeMetrics as one JSON object on stdout. The mux is
// the trainer's: ServoMuxConfig{} with the compensation clamp widened to the policy's action scale.
// test/ros/bag_metrics.test compares it with scripts/analyze on a bag of the same episode.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "asc_fish/core/episode/policy_compensation.h"
#include "asc_fish/core/learning/compensator.h"
#include "asc_fish/core/learning/compensator_observation.h"
#include "asc_fish/core/cpg/cpg_params.h"
#include "asc_fish/core/sim/fish_sim.h"
#include "asc_fish/core/episode/rollout.h"
#include "asc_fish/core/episode/task.h"
#include "asc_fish/core/training/path_controller.h"
#include "asc_fish/core/util/tool_args.h"

using namespace asc_fish;

namespace {

const char* kUsage =
    "usage: evaluate_gait --task TASK.yaml --params PARAMS.yaml [--policy POLICY.bin] [--model MODEL.xml]\n"
    "  --policy  a compensator policy file (Compensator::save, sac_compensator/save_policy); its\n"
    "            mean action is added to the CPG's command. Default: no compensation.\n"
    "Prints {\"score\":..,\"speed_mps\":..,\"energy_j\":..,\"energy_per_m\":..,\"deviation_pct\":..,\n"
    "        \"success\":..,\"steps\":..,\"duration_s\":..,\"progress_m\":..,\"reason\":..}\n";

// JSON has no inf: energy_per_m without progress is written as null.
std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  std::string task_path, params_path, policy_path, model = defaultModelPath();
  ToolArgs args("evaluate_gait", kUsage);
  args.texts({{"--task", &task_path}, {"--params", &params_path}, {"--policy", &policy_path}, {"--model", &model}});
  args.parse(argc, argv);
  if (task_path.empty()) args.fail("--task is required");
  if (params_path.empty()) args.fail("--params is required");
  try {
    const TaskSpec task = loadTaskSpec(task_path);
    const CpgParams params = loadCpgParams(params_path);
    const FishSim sim(model);
    ServoMuxConfig mux;
    std::unique_ptr<Compensator> policy;
    if (!policy_path.empty()) {
      // The file names its own algorithm, sizes, activation, observation and scale.
      policy = loadPolicyCompensator(policy_path);
      mux.compensation_limit = std::max(mux.compensation_limit, policy->actionScale());
    }
    Rollout rollout(sim, task, HopfCpg::Options{}, mux);
    Rollout::Options o;
    o.compensator = actingOnMean(policy.get());
    const RolloutResult r = rollout.run(params, o);
    const EpisodeMetrics& m = r.metrics;
    std::cout << "{\"score\": " << num(m.score) << ", \"speed_mps\": " << num(m.speed_mps)
              << ", \"energy_j\": " << num(m.energy_j) << ", \"energy_per_m\": " << num(m.energy_per_m)
              << ", \"deviation_pct\": " << num(m.deviation_pct) << ", \"success\": " << (m.success ? "true" : "false")
              << ", \"steps\": " << m.steps << ", \"duration_s\": " << num(m.duration_s)
              << ", \"progress_m\": " << num(m.progress_m) << ", \"reason\": \"" << toString(m.reason) << "\"}"
              << std::endl;
    if (m.reason == DoneReason::kDiverged) {
      std::cerr << "evaluate_gait: the simulation diverged: " << r.sim_message << "\n";
      return 1;
    }
  } catch (const std::exception& e) {
    std::cerr << "evaluate_gait: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

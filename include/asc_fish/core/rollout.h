#pragma once
// Rollout: one in-process episode, the same pieces the nodes run: FishSim + HopfCpg (u_g) + an
// optional compensator (u_l) + Task + Reward, a = clamp(u_g + u_l, +-kJointLimit), -> EpisodeMetrics.
//
// Tick k (t_k = k * control period): the CPG is advanced to t_k (not at k = 0: it starts from its
// reset state), u_g = its output, u_l = compensator(state(t_k), current target, u_g), the sim steps
// one control period with a, and the task scores the state at t_{k+1}. This is the order the
// cpg_global node follows when it answers each joint state, so a graph episode can reproduce it.
// Each thread needs its own Rollout (it owns a FishSim copy).
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "asc_fish/core/cpg_params.h"
#include "asc_fish/core/episode_metrics.h"
#include "asc_fish/core/fish_sim.h"
#include "asc_fish/core/hopf_cpg.h"
#include "asc_fish/core/task.h"

namespace asc_fish {

// The local module's hook: compensation from the state, the current target and the CPG command.
using CompensatorFn = std::function<JointVector(const FishState& state, const Eigen::Vector2d& target,
                                                const JointVector& cpg_command)>;

// What happened in one tick, for recording transitions (the SAC replay buffer) or drawing.
struct RolloutTick {
  int step = 0;
  const FishState* before = nullptr;  // state at t_k
  JointVector cpg_command = JointVector::Zero();
  JointVector compensation = JointVector::Zero();
  JointVector applied = JointVector::Zero();  // clamped sum actually sent to the servos
  const FishState* after = nullptr;           // state at t_{k+1}
  TaskStep task;
};
using TickFn = std::function<void(const RolloutTick&)>;

// One row of docs/formats.md trajectory.csv: the state at time t and the command applied from t on.
struct TrajectoryRow {
  FishState state;
  JointVector command = JointVector::Zero();
};

struct RolloutResult {
  EpisodeMetrics metrics;
  std::string sim_message;  // why the simulator failed, when metrics.reason == kDiverged
  std::vector<TrajectoryRow> trajectory;  // filled when asked for
};

class Rollout {
 public:
  struct Options {
    CompensatorFn compensator;   // none: u_l = 0
    TickFn on_tick;              // called after every tick
    bool record_trajectory = false;
  };

  Rollout(const FishSim& sim, const TaskSpec& task, const HopfCpg::Options& cpg = HopfCpg::Options{});

  // Runs one episode with these CPG parameters (validated: CpgParamError). A compensator returning
  // a non-finite value throws std::runtime_error naming the joint.
  RolloutResult run(const CpgParams& params, const Options& options);
  RolloutResult run(const CpgParams& params) { return run(params, Options{}); }

  const Task& task() const { return task_; }
  FishSim& sim() { return sim_; }

 private:
  FishSim sim_;
  Task task_;
  HopfCpg cpg_;
};

// trajectory.csv of docs/formats.md (header: trajectoryColumns() of trajectory_io.h, which reads it).
void writeTrajectoryCsv(std::ostream& out, const std::vector<TrajectoryRow>& rows);
// Atomic (temporary file, then rename). Throws std::runtime_error on an I/O failure.
void writeTrajectoryCsv(const std::string& path, const std::vector<TrajectoryRow>& rows);

}  // namespace asc_fish

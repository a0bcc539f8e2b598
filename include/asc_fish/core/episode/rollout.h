#pragma once
// Rollout: one in-process episode, the same pieces the nodes run: FishSim + HopfCpg (u_g) + an
// optional compensator (u_l) + ServoMux (a) + Task + Reward -> EpisodeMetrics.
//
// Tick k (t_k = k * control period), in the order the graph runs it (docs/graph.md):
//   1. the CPG is advanced to t_k (not at k = 0: each run() starts it from its reset state), u_g;
//   2. u_l = compensator(state(t_k), current target, u_g)                       (sac_compensator);
//   3. a = ServoMux: u_g + clamp(u_l, +-K_l), joint limits, rate limit at the rated speed, stamped
//      t_k; each run() restarts the mux at its safe pose, so tick 0 sends the safe pose (dt = 0) and
//      the output moves from tick 1 on                                               (servo_mux);
//   4. the sim steps one control period with a, and the task scores the state at t_{k+1}.
// The mux is the core class the servo_mux node runs, with the same config (config/servo_mux.yaml,
// loadServoMuxConfig), so what is trained is what runs through the graph.
// Each thread needs its own Rollout (it owns a FishSim copy).
#include <functional>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "asc_fish/core/cpg/cpg_params.h"
#include "asc_fish/core/episode/episode_metrics.h"
#include "asc_fish/core/sim/episode_world.h"
#include "asc_fish/core/sim/fish_sim.h"
#include "asc_fish/core/cpg/hopf_cpg.h"
#include "asc_fish/core/servo/servo_mux.h"
#include "asc_fish/core/episode/task.h"
#include "asc_fish/core/tracking/tracked_view.h"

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
  // What the servos act on in this tick: the mux's output, or, in a world with a command delay of d
  // ticks, the mux's output of tick k - d (the safe pose of tick 0 before that).
  JointVector applied = JointVector::Zero();
  MuxMode mux_mode = MuxMode::kSafePose;
  const FishState* after = nullptr;           // state at t_{k+1}
  // What the compensator will observe of `after` at tick k+1: `after` itself, or with a world's
  // observation noise the noisy copy it is then given (drawn here, once: the same draws in the
  // same order as without this field). Null without a compensator.
  const FishState* observed_after = nullptr;
  TaskStep task;
};
using TickFn = std::function<void(const RolloutTick&)>;

// One row of docs/formats.md trajectory.csv: the state at time t and the command applied from t on.
struct TrajectoryRow {
  FishState state;
  JointVector command = JointVector::Zero();
};

// Where an episode goes on from: the state in which another episode ended (a path's next segment
// starts where the previous one reached its waypoint). It carries everything that runs on between
// ticks in the graph: the simulator's whole state, the CPG's oscillators (phase, radius, offset;
// the new segment's parameters only change their targets, so the command stays continuous) and the
// mux (its last output, so the rate limit sees the same history). An episode's time and energy
// restart at zero; the task's start must be `pose`.
struct RolloutStart {
  std::shared_ptr<const mjData> sim;
  Pose2D pose;
  HopfCpg::State cpg;
  std::shared_ptr<const ServoMux> mux;
  double mux_time = 0.0;  // the mux clock of the episode's first tick
  // The compensation of the last tick: the episode's compensation fades in from it (switchFade).
  JointVector compensation = JointVector::Zero();
};

struct RolloutResult {
  EpisodeMetrics metrics;
  // The state when the episode ended, to go on from (filled when Options::capture_end).
  std::shared_ptr<const RolloutStart> end;
  std::string sim_message;  // why the simulator failed, when metrics.reason == kDiverged
  std::vector<TrajectoryRow> trajectory;  // filled when asked for
};

class Rollout {
 public:
  struct Options {
    CompensatorFn compensator;   // none: u_l = 0
    TickFn on_tick;              // called after every tick
    bool record_trajectory = false;
    // Run the episode in this world (not owned; must outlive run()): its WorldParams are written
    // into the sim's model for this episode and the nominal model's values restored afterwards (also
    // on an exception), the start pose is the task's plus the world's offset, the compensator sees
    // the state with the world's observation noise (a stream seeded by world->noise_seed; the task
    // and metrics see the truth), and the servos act on commands delayed by
    // world->params.command_delay_ticks. Null: the nominal world, bit-identical to before.
    const EpisodeWorld* world = nullptr;
    // Go on from this state instead of the task's start at rest (not owned; must outlive run()).
    // The CPG steps at tick 0 too (it is running), the mux keeps its history, the compensation
    // fades in from the start's (switchFade, path.h); a world's start offset is not applied.
    // Null: start at rest, bit-identical to before.
    const RolloutStart* start = nullptr;
    bool capture_end = false;  // fill RolloutResult::end
    // Called at every tick before the CPG steps, with the state and the current target: the CPG
    // parameters to run from this tick on (set without a restart), or none to keep them. A
    // controller family that follows the bearing to its target (BearingFamily) runs through it.
    std::function<std::optional<CpgParams>(const FishState&, const Eigen::Vector2d&)> cpg_params;
    // The controller (cpg_params and the compensator) sees the fish through the rehearsal tank's
    // tracker (TrackedView, settled on the start for 1 s), as the tank's episodes are steered; the task
    // and the metrics see the truth. Not owned; must outlive run(). Null: the truth, bit-identical to before.
    const EpisodeTracking* tracking = nullptr;
  };

  // `mux` defaults to ServoMuxConfig{}, whose values are those of config/servo_mux.yaml (a test
  // checks it). Throws std::invalid_argument for a mux config that validate() refuses.
  Rollout(const FishSim& sim, const TaskSpec& task, const HopfCpg::Options& cpg = HopfCpg::Options{},
          const ServoMuxConfig& mux = ServoMuxConfig{});

  // Runs one episode with these CPG parameters (validated: CpgParamError). A compensator returning
  // a non-finite value throws std::runtime_error naming the joint.
  RolloutResult run(const CpgParams& params, const Options& options);
  RolloutResult run(const CpgParams& params) { return run(params, Options{}); }

  const Task& task() const { return task_; }
  FishSim& sim() { return sim_; }
  // The model as given to the constructor, which a world's parameters are relative to and which is
  // restored after a run in a world.
  const mjModel& nominalModel() const { return *nominal_model_; }
  const ServoMux& mux() const { return mux_; }

 private:
  RolloutResult runEpisode(const CpgParams& params, const Options& options);

  FishSim sim_;
  // Shared (read only) so a Rollout stays copyable; each copy still owns its own FishSim.
  std::shared_ptr<const mjModel> nominal_model_;
  Task task_;
  HopfCpg cpg_;
  ServoMux mux_;
};

// trajectory.csv of docs/formats.md (header: trajectoryColumns() of trajectory_io.h, which reads it).
void writeTrajectoryCsv(std::ostream& out, const std::vector<TrajectoryRow>& rows);
// Atomic (temporary file, then rename). Throws std::runtime_error on an I/O failure.
void writeTrajectoryCsv(const std::string& path, const std::vector<TrajectoryRow>& rows);

}  // namespace asc_fish

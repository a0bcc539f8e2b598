#include "asc_fish/core/rollout.h"

#include "asc_fish/core/atomic_file.h"
#include "asc_fish/core/trajectory_io.h"

#include <cmath>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace asc_fish {

namespace {
const std::vector<std::string>& jointNameList() {
  static const std::vector<std::string> names(jointNames().begin(), jointNames().end());
  return names;
}
std::vector<double> toStd(const JointVector& v) { return std::vector<double>(v.data(), v.data() + kNumJoints); }
}  // namespace

Rollout::Rollout(const FishSim& sim, const TaskSpec& task, const HopfCpg::Options& cpg,
                 const ServoMuxConfig& mux)
    : sim_(sim), task_(task), cpg_(CpgParams(), cpg), mux_(mux) {}

RolloutResult Rollout::run(const CpgParams& params, const Options& options) {
  cpg_.setParams(params);
  cpg_.reset();
  task_.reset();
  sim_.reset(task_.spec().start);
  // A new episode restarts the mux as the servo_mux node does when the simulator is reset.
  mux_.reset(mux_.config().safe_pose);
  const double dt = sim_.controlPeriod();
  EpisodeMetricsRecorder recorder(task_);
  FishState state = sim_.observe();
  recorder.reset(state);

  RolloutResult result;
  // A generous bound on ticks: the time limit ends the episode long before.
  const int max_steps = static_cast<int>(std::ceil(task_.spec().time_limit / dt)) + 1;
  for (int k = 0; k < max_steps; ++k) {
    if (k > 0) cpg_.step(dt);
    RolloutTick tick;
    tick.step = k;
    tick.before = &state;
    tick.cpg_command = cpg_.output();
    if (options.compensator) {
      tick.compensation = options.compensator(state, task_.currentTarget(), tick.cpg_command);
      for (int j = 0; j < kNumJoints; ++j) {
        if (!std::isfinite(tick.compensation(j))) {
          throw std::runtime_error("Rollout: compensation for " + jointNames()[j] + " is not finite");
        }
      }
    }
    // The graph stamps tick k with the state's time; the mux only uses differences, so t_k = k * dt.
    const double t = k * dt;
    if (mux_.submitCpg(jointNameList(), toStd(tick.cpg_command), t)) {
      throw std::logic_error("Rollout: the mux refused the CPG command");  // finite by construction
    }
    if (options.compensator && mux_.submitCompensation(jointNameList(), toStd(tick.compensation), t)) {
      throw std::logic_error("Rollout: the mux refused the compensation");  // checked finite above
    }
    const MuxOutput out = mux_.update(t);
    tick.applied = out.position;
    tick.mux_mode = out.mode;
    if (options.record_trajectory) result.trajectory.push_back({state, tick.applied});

    const StepStatus status = sim_.step(tick.applied);
    const FishState next = sim_.observe();
    if (status.ok) {
      tick.task = task_.update(next, dt);
    } else {
      tick.task = task_.diverge();
      result.sim_message = status.message;
    }
    recorder.add(next, tick.task);
    tick.after = &next;
    if (options.on_tick) options.on_tick(tick);
    state = next;
    if (tick.task.done) break;
  }
  if (options.record_trajectory && !result.trajectory.empty()) {
    result.trajectory.push_back({state, result.trajectory.back().command});
  }
  result.metrics = recorder.metrics();
  return result;
}

void writeTrajectoryCsv(std::ostream& out, const std::vector<TrajectoryRow>& rows) {
  out << trajectoryColumns() << "\n" << std::setprecision(9);
  for (const TrajectoryRow& r : rows) {
    const FishState& s = r.state;
    out << s.time << "," << s.pose.x << "," << s.pose.y << "," << s.pose.yaw;
    for (int j = 0; j < kNumJoints; ++j) out << "," << s.q(j);
    for (int j = 0; j < kNumJoints; ++j) out << "," << s.dq(j);
    for (int j = 0; j < kNumJoints; ++j) out << "," << s.tau(j);
    out << "," << s.energy;
    for (int j = 0; j < kNumJoints; ++j) out << "," << r.command(j);
    out << "\n";
  }
}

void writeTrajectoryCsv(const std::string& path, const std::vector<TrajectoryRow>& rows) {
  std::ostringstream csv;
  writeTrajectoryCsv(csv, rows);
  writeFileAtomically(path, csv.str());
}

}  // namespace asc_fish

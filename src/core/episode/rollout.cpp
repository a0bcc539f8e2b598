#include "asc_fish/core/episode/rollout.h"

#include "asc_fish/core/episode/path.h"

#include "asc_fish/core/util/atomic_file.h"
#include "asc_fish/core/sim/trajectory_io.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <iomanip>
#include <optional>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace asc_fish {

namespace {
// Restores the nominal model when a run in a world ends, however it ends.
class NominalModelGuard {
 public:
  NominalModelGuard(const mjModel& base, mjModel* m) : base_(base), m_(m) {}
  ~NominalModelGuard() { restoreWorldParams(base_, m_); }
  NominalModelGuard(const NominalModelGuard&) = delete;
  NominalModelGuard& operator=(const NominalModelGuard&) = delete;

 private:
  const mjModel& base_;
  mjModel* m_;
};
}  // namespace

Rollout::Rollout(const FishSim& sim, const TaskSpec& task, const HopfCpg::Options& cpg,
                 const ServoMuxConfig& mux)
    : sim_(sim), nominal_model_(mj_copyModel(nullptr, sim.model()), MjModelDeleter{}), task_(task), cpg_(CpgParams(), cpg), mux_(mux) {
  if (!nominal_model_) throw ModelError("Rollout: cannot copy the fish model");
}

RolloutResult Rollout::run(const CpgParams& params, const Options& options) {
  if (!options.world) return runEpisode(params, options);
  options.world->validate();
  NominalModelGuard guard(*nominal_model_, sim_.mutableModel());
  applyWorldParams(options.world->params, *nominal_model_, sim_.mutableModel());
  return runEpisode(params, options);
}

RolloutResult Rollout::runEpisode(const CpgParams& params, const Options& options) {
  const EpisodeWorld* world = options.world;
  const RolloutStart* from = options.start;
  cpg_.setParams(params);
  task_.reset();
  if (from) {
    const Pose2D& p = from->pose;
    const Pose2D& s = task_.spec().start;
    if (!from->sim || !from->mux) throw std::invalid_argument("Rollout: the start state is incomplete");
    if (std::abs(p.x - s.x) > 1e-9 || std::abs(p.y - s.y) > 1e-9 || std::abs(p.yaw - s.yaw) > 1e-9) {
      throw std::invalid_argument("Rollout: the start state's pose is not the task's start");
    }
    cpg_.setState(from->cpg);
    sim_.restore(*from->sim);
  } else {
    cpg_.reset();
    Pose2D start = task_.spec().start;
    if (world) {
      start.x += world->start_offset.x;
      start.y += world->start_offset.y;
      start.yaw += world->start_offset.yaw;
    }
    sim_.reset(start);
  }
  const bool noisy = world && !world->noise.isZero();
  Rng noise_rng(world ? world->noise_seed : 0);
  const int delay = world ? world->params.command_delay_ticks : 0;
  std::deque<JointVector> in_flight;  // the mux outputs not yet acted on, oldest first
  // A new episode restarts the mux as the servo_mux node does when the simulator is reset; an
  // episode that goes on keeps it running.
  if (from) {
    mux_ = *from->mux;
  } else {
    mux_.reset(mux_.config().safe_pose);
  }
  const double t0 = from ? from->mux_time : 0.0;
  const double dt = sim_.controlPeriod();
  EpisodeMetricsRecorder recorder(task_);
  FishState state = sim_.observe();
  recorder.reset(state);
  // What the controller sees of the fish: the truth, or the tank tracker's newest estimate.
  std::optional<TrackedView> view;
  if (options.tracking) {
    view.emplace(*options.tracking);
    view->settle(state, 1.0);
  }
  FishState seen = view ? view->see(state) : state;
  // What the compensator observes of `seen`: drawn once per tick, when the state is new.
  const auto observe = [&](const FishState& s) { return noisy ? noisyObservation(s, world->noise, &noise_rng) : s; };
  FishState observed;
  if (options.compensator) observed = observe(seen);

  RolloutResult result;
  // Going on from a compensation that is not zero: it fades into this episode's (switchFade).
  const bool fading = from && !from->compensation.isZero();
  const bool compensating = options.compensator || fading;
  JointVector fade_offset = JointVector::Zero();
  // A generous bound on ticks: the time limit ends the episode long before.
  const int max_steps = static_cast<int>(std::ceil(task_.spec().time_limit / dt)) + 1;
  for (int k = 0; k < max_steps; ++k) {
    if (options.cpg_params) {
      if (const std::optional<CpgParams> p = options.cpg_params(seen, task_.currentTarget())) cpg_.setParams(*p);
    }
    if (k > 0 || from) cpg_.step(dt);
    RolloutTick tick;
    tick.step = k;
    tick.before = &state;
    tick.cpg_command = cpg_.output();
    if (options.compensator) {
      tick.compensation = options.compensator(observed, task_.currentTarget(), tick.cpg_command);
      for (int j = 0; j < kNumJoints; ++j) {
        if (!std::isfinite(tick.compensation(j))) {
          throw std::runtime_error("Rollout: compensation for " + jointNames()[j] + " is not finite");
        }
      }
    }
    if (fading) {
      if (k == 0) fade_offset = from->compensation - tick.compensation;
      tick.compensation = switchFade(tick.compensation, fade_offset, k * dt);
    }
    // The graph stamps tick k with the state's time; the mux only uses differences, so t_k = k * dt.
    const double t = t0 + k * dt;
    if (mux_.submitCpg(tick.cpg_command, t)) {
      throw std::logic_error("Rollout: the mux refused the CPG command");  // finite by construction
    }
    if (compensating && mux_.submitCompensation(tick.compensation, t)) {
      throw std::logic_error("Rollout: the mux refused the compensation");  // checked finite above
    }
    const MuxOutput out = mux_.update(t);
    if (delay == 0) {
      tick.applied = out.position;
    } else {
      // Before the first command arrives the servos hold what tick 0 sent (the mux's safe pose).
      if (k == 0) in_flight.assign(delay, out.position);
      in_flight.push_back(out.position);
      tick.applied = in_flight.front();
      in_flight.pop_front();
    }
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
    const FishState seen_next = view ? view->see(next) : next;
    FishState observed_next;
    if (options.compensator) {
      observed_next = observe(seen_next);
      tick.observed_after = &observed_next;
    }
    if (options.on_tick) options.on_tick(tick);
    state = next;
    seen = seen_next;
    observed = observed_next;
    if (tick.task.done) {
      if (options.capture_end) {
        auto end = std::make_shared<RolloutStart>();
        end->sim = sim_.snapshot();
        end->pose = next.pose;
        end->cpg = cpg_.state();
        end->mux = std::make_shared<const ServoMux>(mux_);
        end->mux_time = t + dt;
        end->compensation = tick.compensation;
        result.end = end;
      }
      break;
    }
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

#include "asc_fish/core/episode/policy_compensation.h"
#include "asc_fish/core/training/path_trainer.h"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "asc_fish/core/episode/path.h"
#include "asc_fish/core/learning/compensator_observation.h"
#include "asc_fish/core/training/results_io.h"
#include "asc_fish/core/training/retried_training.h"
#include "asc_fish/core/util/atomic_file.h"

namespace fs = std::filesystem;

namespace asc_fish {

PathTrainer::PathTrainer(const FishSim& sim, const TaskSpec& path, const TrainConfig& config, const CpgParams& initial,
                         const std::string& results_dir, int retries, const FinetuneSource& from)
    : sim_(sim), path_(path), config_(config), initial_(initial), from_(from), dir_(results_dir), retries_(retries) {
  if (retries_ < 0) throw std::invalid_argument("PathTrainer: retries = " + std::to_string(retries_) + " must be >= 0");
  validatePath(path_);
  config_.validate();
  initial_.validate();
  if (config_.start) throw std::invalid_argument("PathTrainer: the config already has a start state");
  fs::create_directories(dir_);
}

std::string PathTrainer::segmentDir(int i) const { return (fs::path(dir_) / ("segment_" + std::to_string(i))).string(); }

PathTrainResult PathTrainer::run(const PathProgressFn& progress, const std::atomic<bool>* stop) {
  PathTrainResult result;
  const int n = static_cast<int>(path_.targets.size());
  std::shared_ptr<const RolloutStart> start;
  Pose2D pose = path_.start;
  CpgParams init = initial_;
  std::vector<SegmentController> segments;
  std::vector<std::unique_ptr<Compensator>> policies;
  for (int i = 0; i < n; ++i) {
    const TaskSpec task = segmentTask(path_, i, pose);
    TrainConfig config = config_;
    config.start = start;
    TrainerProgressFn p;
    if (progress) p = [&, i](const TrainerProgress& tp) { progress(i, n, tp); };
    // The hand-over: an attempt's best controller, run from the segment's start, and the state it ends in.
    SegmentController controller;
    std::unique_ptr<Compensator> policy;
    RolloutResult r;
    const AttemptCheckFn check = [&](const std::string& d) -> std::string {
      controller = segmentControllerFromResults(d, path_.targets[i]);
      policy = controller.policy_file.empty() ? nullptr : loadPolicyCompensator(controller.policy_file);
      Rollout rollout(sim_, task);
      Rollout::Options o;
      o.start = start.get();
      o.capture_end = true;
      if (Compensator* c = policy.get()) o.compensator = actingOnMean(c);
      r = rollout.run(controller.params, o);
      if (r.metrics.success && r.end) return "";
      return std::string(toString(r.metrics.reason)) + ", deviation " + jsonNumberOrNull(r.metrics.deviation_pct) + " %";
    };
    const RetriedTraining t =
        trainWithRetries(sim_, task, config, init, segmentDir(i), retries_, check, p, stop, i == 0 ? from_ : FinetuneSource{});
    result.episodes += t.episodes;
    if (t.stopped) return result;
    if (t.attempt < 0) {
      writeSummary(result, i);
      std::string all;
      for (const std::string& m : t.misses) all += "; " + m;
      throw PathTrainingError("path '" + path_.name + "': the trained controller of segment " + std::to_string(i) +
                              " does not reach waypoint " + std::to_string(i) + " in any of " +
                              std::to_string(retries_ + 1) + " attempts" + all);
    }
    result.wall_clock_s += t.wall_clock_s;
    segments.push_back(controller);
    policies.push_back(std::move(policy));
    start = r.end;
    pose = start->pose;
    init = segments.back().params;
  }
  std::vector<SegmentPolicy> sp;
  for (int i = 0; i < n; ++i) sp.push_back({segments[i].params, policies[i].get()});
  result.run = runPath(sim_, path_, sp, true);
  result.complete = true;
  writePathController(dir_, path_, segments);
  writeTrajectoryCsv((fs::path(dir_) / "trajectory.csv").string(), result.run.trajectory);
  writeSummary(result, -1);
  return result;
}

void PathTrainer::writeSummary(const PathTrainResult& r, int failed_segment) const {
  std::ostringstream s;
  const PathRunResult& p = r.run;
  s << "{\n  \"path\": \"" << path_.name << "\",\n  \"waypoints\": " << path_.targets.size()
    << ",\n  \"complete\": " << (failed_segment < 0 ? "true" : "false")
    << ",\n  \"failed_segment\": " << failed_segment << ",\n  \"reached\": " << p.reached
    << ",\n  \"success\": " << (p.success ? "true" : "false")
    << ",\n  \"max_deviation_pct\": " << jsonNumberOrNull(p.max_deviation_pct) << ",\n  \"energy_j\": " << jsonNumberOrNull(p.energy_j)
    << ",\n  \"progress_m\": " << jsonNumberOrNull(p.progress_m) << ",\n  \"energy_per_m\": " << jsonNumberOrNull(p.energy_per_m)
    << ",\n  \"duration_s\": " << jsonNumberOrNull(p.duration_s) << ",\n  \"rate_limited_ticks\": " << p.rate_limited_ticks
    << ",\n  \"rate_limited_after_switch\": " << p.rate_limited_after_switch
    << ",\n  \"episodes\": " << r.episodes << ",\n  \"wall_clock_s\": " << jsonNumberOrNull(r.wall_clock_s)
    << ",\n  \"segments\": [";
  for (std::size_t i = 0; i < p.segments.size(); ++i) s << (i ? ", " : "") << "\n    " << metricsJson(p.segments[i]);
  s << "\n  ]\n}\n";
  writeFileAtomically((fs::path(dir_) / "summary.json").string(), s.str());
}

}  // namespace asc_fish

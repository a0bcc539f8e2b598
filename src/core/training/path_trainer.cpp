#include "asc_fish/core/episode/policy_compensation.h"
#include "asc_fish/core/training/path_trainer.h"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "asc_fish/core/episode/path.h"
#include "asc_fish/core/learning/compensator_observation.h"
#include "asc_fish/core/training/results_io.h"
#include "asc_fish/core/util/atomic_file.h"

namespace fs = std::filesystem;

namespace asc_fish {
namespace {

std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream s;
  s << std::setprecision(10) << v;
  return s.str();
}

// The training wall-clock a segment's summary.json reports (0 when it has none).
double summaryWallClock(const std::string& dir) {
  if (!fs::exists(fs::path(dir) / "summary.json")) return 0.0;
  return readSummaryJson(dir)["wall_clock_s"].as<double>(0.0);
}

}  // namespace

PathTrainer::PathTrainer(const FishSim& sim, const TaskSpec& path, const TrainConfig& config, const CpgParams& initial,
                         const std::string& results_dir)
    : sim_(sim), path_(path), config_(config), initial_(initial), dir_(results_dir) {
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
    AscTrainer trainer(sim_, task, config, init, segmentDir(i));
    TrainerProgressFn p;
    if (progress) p = [&, i](const TrainerProgress& tp) { progress(i, n, tp); };
    const bool done = trainer.run(p, stop);
    result.episodes += trainer.episodes();
    if (!done) return result;
    result.wall_clock_s += summaryWallClock(segmentDir(i));

    // The hand-over: the segment's best controller, run from its start, and the state it ends in.
    segments.push_back(segmentControllerFromResults(segmentDir(i), path_.targets[i]));
    policies.push_back(segments.back().policy_file.empty() ? nullptr : loadPolicyCompensator(segments.back().policy_file));
    Rollout rollout(sim_, task);
    Rollout::Options o;
    o.start = start.get();
    o.capture_end = true;
    if (Compensator* c = policies.back().get()) {
      o.compensator = actingOnMean(c);
    }
    const RolloutResult r = rollout.run(segments.back().params, o);
    if (!r.metrics.success || !r.end) {
      writeSummary(result, i);
      throw PathTrainingError("path '" + path_.name + "': the trained controller of segment " + std::to_string(i) +
                              " does not reach waypoint " + std::to_string(i) + " (" +
                              toString(r.metrics.reason) + ", deviation " + num(r.metrics.deviation_pct) +
                              " %); results in " + segmentDir(i));
    }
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
    << ",\n  \"max_deviation_pct\": " << num(p.max_deviation_pct) << ",\n  \"energy_j\": " << num(p.energy_j)
    << ",\n  \"progress_m\": " << num(p.progress_m) << ",\n  \"energy_per_m\": " << num(p.energy_per_m)
    << ",\n  \"duration_s\": " << num(p.duration_s) << ",\n  \"rate_limited_ticks\": " << p.rate_limited_ticks
    << ",\n  \"rate_limited_after_switch\": " << p.rate_limited_after_switch
    << ",\n  \"episodes\": " << r.episodes << ",\n  \"wall_clock_s\": " << num(r.wall_clock_s)
    << ",\n  \"segments\": [";
  for (std::size_t i = 0; i < p.segments.size(); ++i) s << (i ? ", " : "") << "\n    " << metricsJson(p.segments[i]);
  s << "\n  ]\n}\n";
  writeFileAtomically((fs::path(dir_) / "summary.json").string(), s.str());
}

}  // namespace asc_fish

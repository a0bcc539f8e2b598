#include "asc_fish/core/training/family_trainer.h"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <sstream>

#include "asc_fish/core/episode/path.h"
#include "asc_fish/core/training/path_controller.h"
#include "asc_fish/core/training/results_io.h"
#include "asc_fish/core/training/retried_training.h"
#include "asc_fish/core/util/atomic_file.h"
#include "asc_fish/core/util/yaml_file.h"

namespace fs = std::filesystem;

namespace asc_fish {
namespace {

int readInt(const YAML::Node& node, const std::string& key, int def, int lo, int hi, const std::string& origin) {
  if (!node[key]) return def;
  int v = 0;
  try {
    v = node[key].as<int>();
  } catch (const YAML::Exception&) {
    throw std::invalid_argument(origin + ": key '" + key + "' must be an integer");
  }
  if (v < lo || v > hi) {
    throw std::invalid_argument(origin + ": key '" + key + "' = " + std::to_string(v) + " must be in [" +
                                std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return v;
}

}  // namespace

FamilySpec familySpecFromYaml(const YAML::Node& node, const std::string& origin) {
  if (!node.IsMap()) throw std::invalid_argument(origin + ": a family spec must be a map");
  refuseUnknownKeys<std::invalid_argument>(node, {"name", "sets", "reach_radius", "time_limit", "reward", "rounds", "retries"},
                                           origin);
  const YAML::Node sets = node["sets"];
  if (!sets || !sets.IsSequence() || sets.size() == 0) {
    throw std::invalid_argument(origin + ": 'sets' must be a non-empty list of {bearing_deg, target}");
  }
  FamilySpec spec;
  for (std::size_t i = 0; i < sets.size(); ++i) {
    const std::string key = "sets[" + std::to_string(i) + "]";
    const YAML::Node s = sets[i];
    if (!s.IsMap()) throw std::invalid_argument(origin + ": " + key + " must be a map {bearing_deg, target}");
    refuseUnknownKeys<std::invalid_argument>(s, {"bearing_deg", "target"}, origin, key + ".");
    FamilySpec::Set set;
    try {
      set.bearing = s["bearing_deg"].as<double>() * M_PI / 180.0;
      set.target = Eigen::Vector2d(s["target"][0].as<double>(), s["target"][1].as<double>());
    } catch (const YAML::Exception&) {
      throw std::invalid_argument(origin + ": " + key + " needs bearing_deg (a number) and target [x, y] (m)");
    }
    if (s["target"].size() != 2) throw std::invalid_argument(origin + ": " + key + ".target must be [x, y] (m)");
    spec.sets.push_back(set);
  }
  // The task keys as a task file has them (task.h), read and checked by the task's own reader; the
  // target is a placeholder far away (each set's own is checked below by familySetTask, naming the set).
  YAML::Node task;
  task["name"] = node["name"] ? node["name"] : YAML::Node("family");
  task["start"]["x"] = 0.0;
  task["start"]["y"] = 0.0;
  task["targets"].push_back(std::vector<double>{1000.0, 0.0});
  for (const char* k : {"reach_radius", "time_limit", "reward"}) {
    if (node[k]) task[k] = node[k];
  }
  TaskSpec t;
  try {
    t = taskSpecFromYaml(task, origin);
  } catch (const TaskError& e) {
    throw std::invalid_argument(e.what());
  }
  spec.name = t.name;
  spec.reach_radius = t.reach_radius;
  spec.time_limit = t.time_limit;
  spec.reward = t.reward;
  spec.rounds = readInt(node, "rounds", -1, 0, 50, origin);
  spec.retries = readInt(node, "retries", 2, 0, 20, origin);
  // The blend bearings as the family file has them (ascending from 0, finite).
  BearingFamily f;
  for (const FamilySpec::Set& s : spec.sets) f.sets.push_back({s.bearing, CpgParams{}});
  try {
    f.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(origin + ": " + e.what());
  }
  for (int i = 0; i < static_cast<int>(spec.sets.size()); ++i) {
    try {
      familySetTask(spec, i);
    } catch (const std::exception& e) {
      throw std::invalid_argument(origin + ": sets[" + std::to_string(i) + "].target: " + e.what());
    }
  }
  return spec;
}

FamilySpec loadFamilySpec(const std::string& path) {
  return familySpecFromYaml(loadYamlFile<std::invalid_argument>(path, "a family spec"), path);
}

TaskSpec familySetTask(const FamilySpec& spec, int i) {
  TaskSpec t;
  t.name = spec.name + "_set" + std::to_string(i);
  t.targets = {spec.sets.at(i).target};
  t.reach_radius = spec.reach_radius;
  t.time_limit = spec.time_limit;
  t.reward = spec.reward;
  validatePath(t);
  return t;
}

FamilyTrainer::FamilyTrainer(const FishSim& sim, const FamilySpec& spec, const TrainConfig& config,
                             const CpgParams& initial, const std::string& results_dir)
    : sim_(sim), spec_(spec), config_(config), initial_(initial), dir_(results_dir) {
  if (spec_.rounds >= 0) config_.rounds = spec_.rounds;
  config_.validate();
  initial_.validate();
  if (config_.start) throw std::invalid_argument("FamilyTrainer: the config has a start state (sets start at rest)");
  for (int i = 0; i < static_cast<int>(spec_.sets.size()); ++i) familySetTask(spec_, i);
  fs::create_directories(dir_);
}

FamilyTrainResult FamilyTrainer::run(const FamilyProgressFn& progress, const std::atomic<bool>* stop) {
  FamilyTrainResult result;
  const int n = static_cast<int>(spec_.sets.size());
  CpgParams init = initial_;
  for (int i = 0; i < n; ++i) {
    const TaskSpec task = familySetTask(spec_, i);
    EpisodeMetrics metrics;
    const AttemptCheckFn check = [&](const std::string& d) -> std::string {
      Rollout rollout(sim_, task);
      metrics = rollout.run(loadCpgParams((fs::path(d) / "cpg_params.yaml").string())).metrics;
      if (metrics.success) return "";
      return std::string("its CPG misses the target (") + toString(metrics.reason) + ", deviation " +
             jsonNumberOrNull(metrics.deviation_pct) + " %)";
    };
    TrainerProgressFn p;
    if (progress) p = [&, i](const TrainerProgress& tp) { progress(i, n, tp); };
    const RetriedTraining t =
        trainWithRetries(sim_, task, config_, init, (fs::path(dir_) / ("set_" + std::to_string(i))).string(),
                         spec_.retries, check, p, stop);
    result.episodes += t.episodes;
    if (t.stopped) return result;
    if (t.attempt < 0) {
      std::string all;
      for (const std::string& m : t.misses) all += "; " + m;
      throw FamilyTrainingError("family '" + spec_.name + "': set " + std::to_string(i) + " reaches its target in none of " +
                                std::to_string(spec_.retries + 1) + " attempts" + all);
    }
    FamilySet set;
    set.bearing = spec_.sets[i].bearing;
    set.params = loadCpgParams((fs::path(t.dir) / "cpg_params.yaml").string());
    set.has_target = true;
    set.trained_for = spec_.sets[i].target;
    result.family.sets.push_back(set);
    init = set.params;
    result.sets.push_back(metrics);
    result.set_dirs.push_back(t.dir);
    result.wall_clock_s += t.wall_clock_s;
  }
  result.complete = true;
  saveBearingFamily((fs::path(dir_) / "family.yaml").string(), result.family,
                    "family '" + spec_.name + "', trained by train_family (set i in set_<i>/ or its retry)");
  std::ostringstream s;
  s << "{\n  \"family\": \"" << spec_.name << "\",\n  \"episodes\": " << result.episodes
    << ",\n  \"wall_clock_s\": " << jsonNumberOrNull(result.wall_clock_s) << ",\n  \"sets\": [";
  for (int i = 0; i < n; ++i) {
    s << (i ? "," : "") << "\n    {\"bearing_deg\": " << jsonNumberOrNull(spec_.sets[i].bearing * 180.0 / M_PI) << ", \"target\": ["
      << jsonNumberOrNull(spec_.sets[i].target.x()) << ", " << jsonNumberOrNull(spec_.sets[i].target.y()) << "], \"dir\": \""
      << fs::path(result.set_dirs[i]).filename().string() << "\", \"metrics\": " << metricsJson(result.sets[i]) << "}";
  }
  s << "\n  ]\n}\n";
  writeFileAtomically((fs::path(dir_) / "summary.json").string(), s.str());
  return result;
}

}  // namespace asc_fish

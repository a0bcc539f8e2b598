#pragma once
// FamilyTrainer: the controller family (cpg/bearing_family.h) trained as the paper
// trains one task. Set i of the family spec is the task of reaching its target from rest at the
// origin heading +x (familySetTask): a gait that reaches a target at bearing b and distance d from
// rest swims about the arc of radius d / (2 sin b), so the sets are gaits of increasing turn rate.
// Set i > 0 starts its ES from set i - 1's trained CPG (a harder turn is a small step from the
// previous one; from a straight gait ES found no gait for a 90 deg target at 1.2 m: docs/family.md).
// Each set is trained by an AscTrainer in results_dir/set_<i>/ (retried with another seed in
// set_<i>_retry<r>/ when its best controller misses: retried_training.h), its CPG checked alone
// (the family blends CPG sets; a compensator the config trains is not part of it). At the end the
// folder gets family.yaml (the family file cpg_global and evaluate_family load) and summary.json
// (docs/formats.md). A killed run resumes (finished sets are not trained again).
//
// Family spec (config/family.yaml; unknown keys refused):
//   name: family
//   sets:                                       # the blend bearing and the training target of each
//     - {bearing_deg: 0, target: [2.5, 0.0]}    # the first at bearing_deg 0 (the straight set)
//     - {bearing_deg: 30, target: [1.4142, 1.4142]}
//   reach_radius: 0.1                           # m, as a task's (task.h)
//   time_limit: 40.0                            # s
//   reward: {v_cap: 0.22, beta: 0.05}
//   rounds: 0                                   # optional: overrides the train config's (0: ES alone)
//   retries: 2                                  # optional (default 2): attempts after a miss
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "asc_fish/core/cpg/bearing_family.h"
#include "asc_fish/core/training/asc_trainer.h"

namespace asc_fish {

struct FamilySpec {
  struct Set {
    double bearing = 0.0;  // rad: the blend bearing at which the set runs alone
    Eigen::Vector2d target = Eigen::Vector2d::Zero();
  };
  std::string name = "family";
  std::vector<Set> sets;
  double reach_radius = 0.1;
  double time_limit = 40.0;
  RewardParams reward;
  int rounds = -1;  // < 0: the train config's
  int retries = 2;
};

// Throws std::invalid_argument prefixed with `origin` naming the key.
FamilySpec familySpecFromYaml(const YAML::Node& node, const std::string& origin);
FamilySpec loadFamilySpec(const std::string& path);
// Set i's task ("<name>_set<i>"), validated as a path of one waypoint (a target inside the start's
// reach radius is refused).
TaskSpec familySetTask(const FamilySpec& spec, int i);

// A family set's training whose every attempt missed its target.
class FamilyTrainingError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

using FamilyProgressFn = std::function<void(int set, int sets, const TrainerProgress& p)>;

struct FamilyTrainResult {
  bool complete = false;
  BearingFamily family;
  std::vector<EpisodeMetrics> sets;  // each set's CPG alone on its own task
  std::vector<std::string> set_dirs; // the attempt that reached
  long episodes = 0;
  double wall_clock_s = 0.0;
};

class FamilyTrainer {
 public:
  // Throws std::invalid_argument for a bad spec, config or initial gait.
  FamilyTrainer(const FishSim& sim, const FamilySpec& spec, const TrainConfig& config, const CpgParams& initial,
                const std::string& results_dir);
  // Throws FamilyTrainingError naming the set and every attempt's miss.
  FamilyTrainResult run(const FamilyProgressFn& progress = nullptr, const std::atomic<bool>* stop = nullptr);

 private:
  FishSim sim_;
  FamilySpec spec_;
  TrainConfig config_;
  CpgParams initial_;
  std::string dir_;
};

}  // namespace asc_fish

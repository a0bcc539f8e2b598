#pragma once
// AscTrainer: Adversarial Structured Control training in process, the `inproc` backend.
// It runs the AdversarialSchedule's phases on Rollouts of the core classes (ES evaluations in worker
// threads, each with its own FishSim and its own frozen copy of the compensator), and after every
// phase writes a checkpoint atomically, so a killed run resumes from its last finished phase.
//
// ES fitness is the episode's mean reward per tick, EpisodeMetrics::score (eq. 7 averaged over the episode):
// with the speed cap v_o this is the paper's objective "as fast as v_o, then as little power as
// possible". The episode's return (a sum) would instead reward slow swimming that arrives just
// before the time limit.
#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "asc_fish/core/training/adversarial_schedule.h"
#include "asc_fish/core/training/candidate_split.h"
#include "asc_fish/core/util/atomic_file.h"
#include "asc_fish/core/learning/compensator.h"
#include "asc_fish/core/cpg/cpg_params.h"
#include "asc_fish/core/sim/fish_sim.h"
#include "asc_fish/core/episode/rollout.h"
#include "asc_fish/core/episode/task.h"
#include "asc_fish/core/sim/world_randomiser.h"

namespace YAML {
class Node;
}

namespace asc_fish {

// One row of episodes.csv (docs/formats.md).
struct EpisodeRow {
  long episode = 0;
  std::string phase;
  int round = 0;
  Module module = Module::kCpg;
  EpisodeMetrics metrics;
  double fitness = 0.0;  // what the phase optimised (ES: mean reward per tick; compensator: return)
};

struct TrainerProgress {
  const Phase* phase = nullptr;
  int phase_index = 0;
  int num_phases = 0;
  long episode = 0;        // training episodes done so far
  long total_episodes = 0; // planned
  double score = 0.0;      // ES: best fitness of the generation; compensator: episode return
  double speed_mps = 0.0;
  double energy_j = 0.0;
  double elapsed_s = 0.0;
  double eta_s = 0.0;
};
using TrainerProgressFn = std::function<void(const TrainerProgress&)>;
// The progress after `episodes` training episodes of `phases` (both backends); the ETA from the
// mean wall time per episode so far.
TrainerProgress trainerProgress(const Phase& phase, int phase_index, const std::vector<Phase>& phases, long episodes,
                                double score, const EpisodeMetrics& m, double elapsed_s);

// Called when a phase ends, with the controller it produced (e.g. to push it to live nodes).
using PhaseDoneFn = std::function<void(const Phase& phase, const CpgParams& params, const std::string& policy_path)>;

struct EvaluationSet {
  bool present = false;
  EpisodeMetrics metrics;
};

class AscTrainer {
 public:
  // Throws on a bad config, task or initial parameters. results_dir is created if missing; when it
  // holds a checkpoint of the same task and config, run() resumes from it.
  AscTrainer(const FishSim& sim, const TaskSpec& task, const TrainConfig& config, const CpgParams& initial,
             const std::string& results_dir);
  ~AscTrainer();

  // Runs the remaining phases. Returns true when the schedule is complete (results written), false
  // when `stop` was set or `max_phases` phases ran in this call (the checkpoint is written either way).
  bool run(const TrainerProgressFn& progress = nullptr, const std::atomic<bool>* stop = nullptr,
           int max_phases = -1, const PhaseDoneFn& phase_done = nullptr);

  // Shares each ES generation's candidates with other processes (candidate_split.h); process 0
  // alone writes files. Null (the default): this process evaluates every candidate. Call before run().
  void setCandidateSplit(CandidateSplit* split) { split_ = split; }

  const std::vector<Phase>& phases() const { return phases_; }
  int completedPhases() const { return completed_; }
  long episodes() const { return episodes_; }
  const CpgParams& params() const { return params_; }
  Compensator* compensator() { return compensator_.get(); }
  bool compensatorActive() const { return compensator_trained_; }
  const std::vector<EpisodeRow>& rows() const { return rows_; }
  bool resumed() const { return resumed_; }

  // One evaluation episode (not counted as training) of these parameters, with the current
  // compensator acting on its mean when use_compensator.
  RolloutResult evaluate(const CpgParams& params, bool use_compensator, bool record_trajectory);

  // The best controller verified so far: after each phase, the phase's controller (its CPG, plus
  // the compensator once it has learnt) runs one evaluation episode, and is kept when its score
  // beats the best so far. summary.json's `final` is this one, so it is never worse than `after_es`.
  const CpgParams& bestParams() const { return best_params_; }
  double bestScore() const { return best_score_; }
  const std::string& bestPhase() const { return best_phase_; }

 private:
  void runEsPhase(const Phase& phase, int phase_index, const TrainerProgressFn& progress, const std::atomic<bool>* stop);
  void runCompensatorPhase(const Phase& phase, int phase_index, const TrainerProgressFn& progress,
                           const std::atomic<bool>* stop);
  void writeCheckpoint();
  bool loadCheckpoint();
  void writeResults();
  void cloneCompensatorForWorkers();
  void verifyPhase(const Phase& phase);
  RolloutResult evaluateWith(const CpgParams& params, Compensator* comp, bool record_trajectory);
  double elapsed() const;
  std::string path(const std::string& name) const;
  std::string configFingerprint() const;

  FishSim sim_;
  TaskSpec task_;
  TrainConfig config_;
  std::string dir_;
  std::vector<Phase> phases_;
  CpgParams initial_;
  CpgParams params_;
  std::unique_ptr<Compensator> compensator_;
  std::vector<std::unique_ptr<Compensator>> worker_compensators_;
  std::vector<std::unique_ptr<Rollout>> rollouts_;
  // config.randomisation's worlds (null: nominal training) and that file's text, for the fingerprint.
  std::unique_ptr<WorldRandomiser> randomiser_;
  std::string randomisation_text_;
  // The world of the training episode (or ES generation) that starts after `episodes` episodes.
  std::unique_ptr<EpisodeWorld> trainingWorld(long episodes) const;
  CandidateSplit* split_ = nullptr;
  bool writesFiles() const { return split_ == nullptr || split_->rank() == 0; }
  bool compensator_trained_ = false;
  int completed_ = 0;
  long episodes_ = 0;
  double wall_before_ = 0.0;  // training wall-clock of earlier (resumed) runs
  double started_ = 0.0;
  bool resumed_ = false;
  std::vector<EpisodeRow> rows_;
  EvaluationSet after_es0_;
  CpgParams best_params_;
  double best_score_ = -1e300;
  std::string best_phase_;        // "" before the first phase
  bool best_uses_compensator_ = false;
  EpisodeMetrics best_metrics_;
};

// A monotonic clock in seconds, for the trainers' wall_clock_s (both backends).
double steadySeconds();

// Files of a results folder.
void writeEpisodesCsv(const std::string& path, const std::vector<EpisodeRow>& rows);
std::string metricsJson(const EpisodeMetrics& m);
// What ES maximises for an episode: EpisodeMetrics::score, the mean reward per tick (both backends).
double esFitness(const EpisodeMetrics& m);
// Up to max_rows rows of an episodes.csv written by writeEpisodesCsv (throws on a truncated row).
std::vector<EpisodeRow> readEpisodesCsv(const std::string& path, long max_rows);
// Metrics in a checkpoint's state.yaml, and back.
YAML::Node metricsYaml(const EpisodeMetrics& m);
EpisodeMetrics metricsFromYaml(const YAML::Node& n);

// The end of a phase on disk, for both backends. `state` is the checkpoint's state.yaml; with
// save_learner (the compensator has learnt) the whole learner goes to checkpoint/learner_<completed>.bin
// first and `state` names it. Then checkpoint/episodes.csv, then state.yaml, atomically and last: it
// is the commit point, so a run killed mid-write resumes from the previous checkpoint. Older learner
// files are removed; the results' cpg_params.yaml, policy.bin (with save_policy) and episodes.csv follow.
using SaveFileFn = std::function<void(const std::string& path)>;
// The checkpoint/state.yaml in dir, or a null node when there is none. Refuses (std::runtime_error,
// saying what to do) a checkpoint of `another` run (fingerprint), then one of this run in another format.
YAML::Node readPhaseCheckpoint(const std::string& dir, const std::string& fingerprint, int format,
                               const std::string& another);
// The checkpoint's episodes.csv, which must hold the `episodes` rows state.yaml counts.
std::vector<EpisodeRow> readCheckpointRows(const std::string& dir, long episodes);
void writePhaseCheckpoint(const std::string& dir, YAML::Node& state, int completed, const std::vector<EpisodeRow>& rows,
                          const CpgParams& params, const std::string& phase_name, const SaveFileFn& save_learner,
                          const SaveFileFn& save_policy);

}  // namespace asc_fish

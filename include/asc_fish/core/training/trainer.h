#pragma once
// Trainer: Adversarial Structured Control training (paper III-B) over an EpisodeBackend. It runs
// the AdversarialSchedule's phases (ES on the CPG through CpgSearch's ask()/tell(), seeded per
// phase; compensator phases with the CPG frozen), keeps the best verified controller, writes a
// checkpoint after every phase (state.yaml last, the commit point) and the results folder at the
// end (docs/trainer.md, docs/formats.md). The backend decides where episodes run: InprocBackend
// (threads, AscTrainer), the trainer node (one by one through the ROS graph).
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "asc_fish/core/cpg/cpg_params.h"
#include "asc_fish/core/episode/task.h"
#include "asc_fish/core/training/adversarial_schedule.h"
#include "asc_fish/core/training/candidate_split.h"
#include "asc_fish/core/training/episode_backend.h"
#include "asc_fish/core/training/results_io.h"
#include "asc_fish/core/training/training_start.h"

namespace asc_fish {

// How a phase's controller fared in its verification: its nominal episodes (TrainConfig::
// verify_repeats of them on a fish, one in process) and, with TrainConfig::verify_worlds, the
// verification worlds too.
struct VerificationVerdict {
  int nominal_episodes = 1;
  int nominal_successes = 0;  // nominal episodes that reached the target
  int episodes = 1;           // nominal and verification worlds
  int successes = 0;          // episodes that reached the target
  double mean_score = 0.0;    // over all of them
};
// The rule of the best verified: reaching the target in the nominal world most often first (the
// nominal result is never given up for robustness), then in more of all the episodes, then a
// higher mean score. As rates: a checkpoint's verdict may have had other counts.
bool betterVerdict(const VerificationVerdict& a, const VerificationVerdict& b);

struct TrainerProgress {
  const Phase* phase = nullptr;
  int phase_index = 0;
  int num_phases = 0;
  long episode = 0;        // training episodes done so far
  long total_episodes = 0; // planned
  double score = 0.0;      // ES: best fitness of the generation; compensator: the episode's score
  double speed_mps = 0.0;
  double energy_j = 0.0;
  double elapsed_s = 0.0;
  double eta_s = 0.0;      // from the mean wall time per episode so far
};
using TrainerProgressFn = std::function<void(const TrainerProgress&)>;
// Called when a phase ends, with the controller it produced (e.g. to push it to live nodes).
using PhaseDoneFn = std::function<void(const Phase& phase, const CpgParams& params, const std::string& policy_path)>;

// A monotonic clock in seconds, for wall_clock_s.
double steadySeconds();

class Trainer {
 public:
  // Throws on a bad config, task or initial parameters, or a results folder holding a checkpoint
  // of another run (naming the first key of the fingerprint that differs). results_dir is created
  // if missing; when it holds a checkpoint of this run, run() resumes from it.
  // A fine-tune (`from` not empty, training_start.h): `initial` is from's CPG; run() first loads
  // from's learner and policy into the backend's compensator, which acts from the first episode
  // when from.compensating, and verifies that start as phase "init", so the best verified is never
  // worse than the controller the fine-tune was given. The checkpoint records from
  // (finetuneFingerprint): a resume from another folder is refused.
  Trainer(EpisodeBackend& backend, const TaskSpec& task, const TrainConfig& config, const CpgParams& initial,
          const std::string& results_dir, const FinetuneSource& from = {});

  // Runs the remaining phases. True when the schedule is complete (results written); false when
  // `stop` was set or `max_phases` phases ran in this call. A phase that `stop` interrupts is
  // dropped: the trainer goes back to the last checkpoint, and the phase runs again from its start
  // (a compensator phase from the learner saved at its start) in the next run(), in this process
  // or another.
  bool run(const TrainerProgressFn& progress = nullptr, const std::atomic<bool>* stop = nullptr, int max_phases = -1,
           const PhaseDoneFn& phase_done = nullptr);

  // One of several processes stepping the same schedule (candidate_split.h): process 0 alone
  // writes the results folder; another keeps only its phase-start learner there, under its rank's
  // name, and removes it when the phase ends. Null (the default): the only process. The backend
  // splits the candidates (InprocBackend::setCandidateSplit). Call before run().
  void setCandidateSplit(const CandidateSplit* split) { split_ = split; }

  const std::vector<Phase>& phases() const { return phases_; }
  int completedPhases() const { return completed_; }
  long episodes() const { return episodes_; }
  const CpgParams& params() const { return params_; }
  const std::vector<EpisodeRow>& rows() const { return rows_; }
  // Every verification episode so far, in order (checkpointed in state.yaml; verification.csv).
  const std::vector<VerificationRow>& verifications() const { return verify_rows_; }
  bool resumed() const { return resumed_; }
  bool compensatorActive() const { return compensator_trained_; }

  // The best controller verified so far: after each phase, the phase's controller (its CPG, plus
  // the compensator once it has learnt) runs one evaluation episode and is kept when it beats the
  // best so far (reached the target first, then the score). summary.json's `final` is this one, so
  // it is never worse than `after_es`.
  const CpgParams& bestParams() const { return best_params_; }
  double bestScore() const { return best_metrics_.score; }
  const std::string& bestPhase() const { return best_phase_; }

 private:
  bool runEsPhase(const Phase& phase, const TrainerProgressFn& progress, const std::atomic<bool>* stop);
  bool runCompensatorPhase(const Phase& phase, const TrainerProgressFn& progress, const std::atomic<bool>* stop);
  void addRow(const Phase& phase, const EpisodeMetrics& m, double fitness);
  void report(const TrainerProgressFn& progress, const Phase& phase, double score, const EpisodeMetrics& m) const;
  void verify(const std::string& phase_name);
  void applyStart();
  void writeCheckpoint();
  bool loadCheckpoint();
  void startAfresh();
  void writeResults();
  double elapsed() const;
  void pauseClock();
  std::string path(const std::string& name) const;
  bool writesFiles() const { return split_ == nullptr || split_->rank() == 0; }

  EpisodeBackend& backend_;
  const CandidateSplit* split_ = nullptr;
  TaskSpec task_;
  TrainConfig config_;
  std::string dir_;
  std::string fingerprint_;  // runFingerprint, as YAML text
  std::vector<Phase> phases_;
  CpgParams initial_, params_;
  FinetuneSource from_;
  bool start_pending_ = false;  // from_'s compensator is still to be loaded into the backend
  bool compensator_trained_ = false;
  int completed_ = 0;
  long episodes_ = 0;
  double wall_before_ = 0.0;  // training wall-clock of earlier runs (and calls)
  double started_ = 0.0;
  bool resumed_ = false;
  std::vector<EpisodeRow> rows_;
  std::vector<VerificationRow> verify_rows_;
  EvaluationSet after_es0_;
  EpisodeMetrics last_metrics_;  // the last phase's verification
  CpgParams best_params_;
  std::string best_phase_;  // "" before the first phase
  bool best_uses_compensator_ = false;
  EpisodeMetrics best_metrics_;
  // With verify_worlds: the best's and the last phase's verdict over the nominal and verification worlds.
  VerificationVerdict best_verdict_, last_verdict_;
};

}  // namespace asc_fish

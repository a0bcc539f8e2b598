#pragma once
// GraphTrainer: the `graph` backend of ASC training. The same AdversarialSchedule and the same
// EvolutionStrategy (ask()/tell(), seeded per phase as AscTrainer seeds it) as the in-process
// AscTrainer, but every episode is run one at a time by an EpisodeBackend: the trainer node, which
// runs it through the topics (the simulator in lockstep, or a real fish). The compensator lives in
// the backend (the sac_compensator node): it learns during compensator phases and acts on its mean
// otherwise. Results folder and checkpoint as AscTrainer's (docs/formats.md), checkpointed after
// every phase (state.yaml last, as the commit point), so a killed run resumes at its last phase.
// ES fitness is the episode's mean reward rate, score / duration, as in AscTrainer; each
// generation evaluates the population then the mean, and the phase keeps the best evaluated.
#include <atomic>
#include <string>
#include <vector>

#include "asc_fish/core/training/adversarial_schedule.h"
#include "asc_fish/core/training/asc_trainer.h"
#include "asc_fish/core/cpg/cpg_params.h"
#include "asc_fish/core/episode/episode_metrics.h"
#include "asc_fish/core/episode/task.h"

namespace asc_fish {

// Runs episodes for the GraphTrainer. Every method throws std::runtime_error when it cannot do it.
class EpisodeBackend {
 public:
  virtual ~EpisodeBackend() = default;
  // One episode with these CPG parameters and the backend's compensator.
  virtual EpisodeMetrics runEpisode(const CpgParams& params) = 0;
  // The compensator learns (exploring) during the following episodes, or acts on its mean.
  virtual void setLearning(bool on) = 0;
  // Off: the compensator outputs zero (the initial open-loop episode and phase es0, before it has
  // learnt anything, as in process); on: it acts.
  virtual void setCompensating(bool on) = 0;
  // The deployable policy (results policy.bin), and the whole learner (the checkpoint).
  virtual void savePolicy(const std::string& path) = 0;
  virtual void loadPolicy(const std::string& path) = 0;
  virtual void saveLearner(const std::string& path) = 0;
  virtual void loadLearner(const std::string& path) = 0;
};

class GraphTrainer {
 public:
  // Throws on a bad config, task or initial parameters, or a results folder holding a checkpoint
  // of another run. results_dir is created if missing.
  GraphTrainer(EpisodeBackend& backend, const TaskSpec& task, const TrainConfig& config, const CpgParams& initial,
               const std::string& results_dir);

  // As AscTrainer::run: true when the schedule is complete (summary.json written), false when
  // `stop` was set (the unfinished phase is dropped; the checkpoint stays at the last finished one).
  bool run(const TrainerProgressFn& progress = nullptr, const std::atomic<bool>* stop = nullptr,
           const PhaseDoneFn& phase_done = nullptr);

  const std::vector<Phase>& phases() const { return phases_; }
  int completedPhases() const { return completed_; }
  long episodes() const { return episodes_; }
  const CpgParams& params() const { return params_; }
  const std::vector<EpisodeRow>& rows() const { return rows_; }
  bool resumed() const { return resumed_; }

 private:
  void runEsPhase(const Phase& phase, int index, const TrainerProgressFn& progress, const std::atomic<bool>* stop);
  void runCompensatorPhase(const Phase& phase, int index, const TrainerProgressFn& progress,
                           const std::atomic<bool>* stop);
  void addRow(const Phase& phase, const EpisodeMetrics& m, double fitness);
  void report(const TrainerProgressFn& progress, const Phase& phase, int index, double score,
              const EpisodeMetrics& m) const;
  void writeCheckpoint();
  bool loadCheckpoint();
  void writeResults();
  std::string path(const std::string& name) const;
  std::string fingerprint() const;
  double elapsed() const;

  EpisodeBackend& backend_;
  TaskSpec task_;
  TrainConfig config_;
  std::string dir_;
  std::vector<Phase> phases_;
  CpgParams initial_, params_;
  bool compensator_trained_ = false;
  int completed_ = 0;
  long episodes_ = 0;
  double wall_before_ = 0.0, started_ = 0.0;
  bool resumed_ = false;
  std::vector<EpisodeRow> rows_;
  EvaluationSet initial_metrics_, after_es0_;
};

}  // namespace asc_fish

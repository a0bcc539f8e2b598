#pragma once
// InprocBackend: episodes as Rollouts of the core classes in this process (the `inproc` backend).
// An ES generation runs in `threads` worker threads, each with its own Rollout (its own FishSim)
// and its own frozen copy of the compensator; a compensator episode runs on the first Rollout with
// the learner itself. With config.randomisation the training episodes run in the worlds of
// TrainingWorlds (training_worlds.h); evaluations run in the nominal world.
#include <memory>
#include <string>
#include <vector>

#include "asc_fish/core/episode/rollout.h"
#include "asc_fish/core/episode/task.h"
#include "asc_fish/core/learning/compensator.h"
#include "asc_fish/core/sim/fish_sim.h"
#include "asc_fish/core/training/adversarial_schedule.h"
#include "asc_fish/core/training/candidate_split.h"
#include "asc_fish/core/training/episode_backend.h"
#include "asc_fish/core/training/training_worlds.h"

namespace asc_fish {

class InprocBackend : public EpisodeBackend {
 public:
  // Throws std::invalid_argument on a randomisation file that cannot be read or is refused.
  InprocBackend(const FishSim& sim, const TaskSpec& task, const TrainConfig& config);
  ~InprocBackend() override;

  std::string name() const override { return "inproc"; }
  // Of the compiled model (MuJoCo's binary form): whatever file it came from, what the episodes run.
  std::string modelHash() const override { return model_hash_; }
  std::vector<EpisodeMetrics> evaluateCandidates(const std::vector<CpgParams>& candidates, bool compensating,
                                                 long first_episode, const std::atomic<bool>* stop) override;
  EpisodeMetrics runCompensatorEpisode(const CpgParams& params, bool learn, long episode) override;
  // In the threads, each episode with its own acting copy of the learner, seeded by (seed, episode).
  // Every process of a split runs all of them (they are not split across ranks).
  bool collects() const override { return true; }
  std::vector<EpisodeMetrics> collectCompensatorEpisodes(const CpgParams& params, long first_episode,
                                                         int count) override;
  EpisodeMetrics evaluate(const CpgParams& params, bool compensating, std::vector<TrajectoryRow>* trajectory) override;
  EpisodeMetrics evaluateInVerificationWorld(const CpgParams& params, bool compensating, int k) override;
  // The nominal world from the task's start, the compensator on its mean: nothing random.
  bool deterministicEvaluation() const override { return true; }
  bool emulatesTracker() const override { return true; }
  void savePolicy(const std::string& path) override { compensator_->save(path); }
  void loadPolicy(const std::string& path) override;
  void saveLearner(const std::string& path) override { compensator_->saveLearner(path); }
  void loadLearner(const std::string& path) override;

  // One nominal episode with `comp` (null: none) acting on its mean.
  RolloutResult rollout(const CpgParams& params, Compensator* comp, bool record_trajectory);
  Compensator* compensator() { return compensator_.get(); }
  const CompensatorConfig& compensatorConfig() const { return config_.compensator; }
  // With a split, evaluateCandidates runs the candidates this process's threads claim and
  // exchange() fills in the rest (candidate_split.h). Null: every candidate here.
  void setCandidateSplit(CandidateSplit* split) { split_ = split; }

 private:
  void refreshWorkerCopies();
  // A file in the temp folder named for this process (its pid and rank) and this backend.
  std::string scratchPath(const std::string& what) const;

  TrainConfig config_;
  std::string model_hash_;
  std::unique_ptr<Compensator> compensator_;
  // Each worker acts with its own copy: act() uses scratch buffers and is not shared across threads.
  std::vector<std::unique_ptr<Compensator>> worker_compensators_;
  bool workers_stale_ = true;  // the learner changed since the copies were made
  std::vector<std::unique_ptr<Rollout>> rollouts_;
  TrainingWorlds worlds_;
  CandidateSplit* split_ = nullptr;
};

}  // namespace asc_fish

#pragma once
// EpisodeBackend: what the Trainer needs of the world it trains in. It owns the compensator (in
// process: a Compensator object; through the graph: the sac_compensator node) and runs episodes:
// a batch of ES candidates, one compensator episode learning or not, an evaluation. The Trainer
// holds the schedule and everything written to disk; a backend holds nothing the results depend
// on but the compensator's learner, which it saves and loads on request.
// Every method throws std::runtime_error when it cannot do what it says.
#include <atomic>
#include <optional>
#include <string>
#include <vector>

#include "asc_fish/core/cpg/cpg_params.h"
#include "asc_fish/core/episode/episode_metrics.h"
#include "asc_fish/core/episode/rollout.h"
#include "asc_fish/core/training/adversarial_schedule.h"
#include "asc_fish/core/training/training_worlds.h"

namespace asc_fish {

// The compensator config a training config's learner is built with (its observation's sizes, the
// fish's joints): the one rule for InprocBackend's learner and the one the graph trainer hands to
// the sac_compensator node, so both learn the same object.
CompensatorConfig learnerConfig(const TrainConfig& config);

class EpisodeBackend {
 public:
  virtual ~EpisodeBackend() = default;

  // "inproc", "graph", ...: in the resume fingerprint, so one backend does not resume another's run.
  virtual std::string name() const = 0;
  // A hash of the model the episodes run in (empty: none known, e.g. a real fish).
  virtual std::string modelHash() const = 0;

  // The episodes of one ES generation, one per candidate, in order: the compensator acting on its
  // mean when `compensating` (else outputting zero), nothing learning. `first_episode` is the
  // number of training episodes before the batch (a randomised backend draws the generation's world
  // from it). The candidates are independent, so a backend may run them in any order or place
  // (threads, ranks); the result must not depend on that. Fewer results than candidates: *stop was
  // set and the rest did not run (the trainer drops the generation).
  virtual std::vector<EpisodeMetrics> evaluateCandidates(const std::vector<CpgParams>& candidates, bool compensating,
                                                         long first_episode, const std::atomic<bool>* stop) = 0;
  // One training episode of the compensator with the CPG frozen at `params`: exploring, storing its
  // transitions and updating when `learn`, else acting on its mean. `episode` as first_episode.
  virtual EpisodeMetrics runCompensatorEpisode(const CpgParams& params, bool learn, long episode) = 0;
  // TrainConfig::compensator_collectors > 1: `count` learning episodes (indices first_episode, ...)
  // exploring with one snapshot of the compensator, each in its own world and exploration stream
  // (drawn from the seed and its index, so where it runs does not matter), then their transitions
  // stored in episode order and the updates. Only a backend whose collects() is true can
  // (the default throws std::runtime_error).
  virtual bool collects() const { return false; }
  virtual std::vector<EpisodeMetrics> collectCompensatorEpisodes(const CpgParams& params, long first_episode,
                                                                 int count);
  // One evaluation episode (not training) in the nominal world, the compensator acting on its mean
  // when `compensating`. With `trajectory` the backend records it there when it can (else empty).
  virtual EpisodeMetrics evaluate(const CpgParams& params, bool compensating, std::vector<TrajectoryRow>* trajectory) = 0;
  // The same in verification world k (TrainingWorlds::verification; TrainConfig::verify_worlds).
  virtual EpisodeMetrics evaluateInVerificationWorld(const CpgParams& params, bool compensating, int k) = 0;
  // True when evaluate() gives the same episode every time for the same controller (in process:
  // the nominal world from its exact start), so TrainConfig::verify_repeats has nothing to add.
  virtual bool deterministicEvaluation() const { return false; }
  // Its episodes can be steered on an emulated tank tracker (TrainConfig::tracker): in process. A
  // fish's episodes are steered on its own tracker.
  virtual bool emulatesTracker() const { return false; }

  // The deployable policy (results policy.bin) and the whole learner (networks, optimisers, replay
  // buffer, random stream: the checkpoint).
  virtual void savePolicy(const std::string& path) = 0;
  virtual void loadPolicy(const std::string& path) = 0;
  virtual void saveLearner(const std::string& path) = 0;
  virtual void loadLearner(const std::string& path) = 0;
};

// A backend that runs one episode at a time somewhere else (the ROS graph, a real fish), its
// compensator switched by two calls. Stops between candidates. A randomised one (setTrainingWorlds)
// is handed the world of each training episode by applyWorld, by InprocBackend's rule.
class SerialBackend : public EpisodeBackend {
 public:
  // One episode with these CPG parameters and the compensator as last switched.
  virtual EpisodeMetrics runEpisode(const CpgParams& params) = 0;
  // The compensator learns (exploring) during the following episodes, or acts on its mean.
  virtual void setLearning(bool on) = 0;
  // Off: the compensator outputs zero (before it has learnt anything, as in process); on: it acts.
  virtual void setCompensating(bool on) = 0;
  // The following episodes run in `world` (null: the nominal world) until the next call. Called
  // only with training worlds set, and only when the world changes: once per ES generation (its
  // candidates share one world), before each compensator episode, and with null before the first
  // verification or evaluation after a randomised episode.
  virtual void applyWorld(const EpisodeWorld* world);

  std::vector<EpisodeMetrics> evaluateCandidates(const std::vector<CpgParams>& candidates, bool compensating,
                                                 long first_episode, const std::atomic<bool>* stop) override;
  EpisodeMetrics runCompensatorEpisode(const CpgParams& params, bool learn, long episode) override;
  EpisodeMetrics evaluate(const CpgParams& params, bool compensating, std::vector<TrajectoryRow>* trajectory) override;
  EpisodeMetrics evaluateInVerificationWorld(const CpgParams& params, bool compensating, int k) override;

 protected:
  // Switches only what changed since the last call (a switch of learning also ends the learner's
  // transition chain). forgetSwitches(): the other side restarted, switch everything again.
  void switchTo(bool compensating, bool learning);
  void forgetSwitches();
  // Randomised training: the worlds of the training episodes (default: all nominal, applyWorld is
  // never called).
  void setTrainingWorlds(TrainingWorlds worlds) { worlds_ = std::move(worlds); }

 private:
  // Applies `world` unless it is the one in force; `key` names it (its episode index, -1 nominal).
  void switchWorld(std::unique_ptr<EpisodeWorld> world, long key);

  std::optional<bool> compensating_, learning_;
  TrainingWorlds worlds_;
  std::optional<long> world_key_;  // the world in force: unknown until the first applyWorld
};

}  // namespace asc_fish

#pragma once
// AscTrainer: ASC training in process, the small public API of tools (train_asc) and of trainers
// built on it: the one Trainer over an InprocBackend (Rollouts in `config.threads` worker threads).
// Construct it from a sim, task, TrainConfig, initial gait and results folder, and run() it.
#include <string>

#include "asc_fish/core/training/inproc_backend.h"
#include "asc_fish/core/training/trainer.h"

namespace asc_fish {

namespace detail {
// Base from member: the backend is built before the Trainer that holds a reference to it.
struct InprocBackendHolder {
  InprocBackendHolder(const FishSim& sim, const TaskSpec& task, const TrainConfig& config)
      : backend(sim, task, config) {}
  InprocBackend backend;
};
}  // namespace detail

class AscTrainer : private detail::InprocBackendHolder, public Trainer {
 public:
  // Throws on a bad config, task, initial parameters or randomisation file, or a checkpoint of
  // another run in results_dir.
  AscTrainer(const FishSim& sim, const TaskSpec& task, const TrainConfig& config, const CpgParams& initial,
             const std::string& results_dir, const FinetuneSource& from = {})
      : InprocBackendHolder(sim, task, config), Trainer(backend, task, config, initial, results_dir, from) {}

  // One evaluation episode (not counted as training) of these parameters, with the current
  // compensator acting on its mean when use_compensator.
  RolloutResult evaluate(const CpgParams& params, bool use_compensator, bool record_trajectory) {
    return backend.rollout(params, use_compensator ? backend.compensator() : nullptr, record_trajectory);
  }
  Compensator* compensator() { return backend.compensator(); }
  // Shares each ES generation's candidates with other processes (candidate_split.h): the backend
  // evaluates this process's share, the trainer writes files on process 0 alone. Null (the
  // default): this process evaluates every candidate. Call before run().
  void setCandidateSplit(CandidateSplit* split) {
    backend.setCandidateSplit(split);
    Trainer::setCandidateSplit(split);
  }
  InprocBackend& inprocBackend() { return backend; }
};

}  // namespace asc_fish

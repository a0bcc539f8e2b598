#pragma once
// Where a training starts: the one reading of the tools' and the trainer node's `init` (train_asc,
// train_path, ~init) into an initial CPG and, for a fine-tune, the compensator it goes on from.
// `init` is hand | random | random:N | a CPG parameter file (initialGait, random_gait.h), or a
// finished training's results folder (docs/training.md, "Fine-tuning"): its cpg_params.yaml is the
// initial CPG, its policy.bin the compensator's start (over its checkpoint's last learner: the
// replay buffer, the temperature and the counters go on), and the compensator acts from the first
// episode when that training's final controller used it (summary.json's final_uses_compensator).
#include <cstdint>
#include <string>

#include "asc_fish/core/cpg/cpg_params.h"

namespace YAML {
class Node;
}

namespace asc_fish {

// A fine-tune's source (empty dir: not a fine-tune).
struct FinetuneSource {
  std::string dir;           // absolute, normalised
  std::string policy_file;   // dir/policy.bin; empty when the folder has none
  std::string learner_file;  // dir/checkpoint/<the learner state.yaml names>; empty when none
  bool compensating = false; // the folder's final controller uses its compensator
  bool empty() const { return dir.empty(); }
};

struct TrainingStart {
  CpgParams cpg;
  FinetuneSource from;
};

// The results folder `dir` as a fine-tune's source. Throws std::invalid_argument naming the folder
// when it has no cpg_params.yaml (not a results folder) or no summary.json (the training has not
// finished), when summary.json says the final controller uses a compensator and there is no
// policy.bin, and what loadCpgParams throws for its cpg_params.yaml.
FinetuneSource finetuneSource(const std::string& dir, CpgParams* cpg);

// `init` as above: a folder is a fine-tune's source, anything else initialGait(init, training_seed).
TrainingStart trainingStart(const std::string& init, std::uint64_t training_seed);

// What the run's checkpoint records of its source, so that a resume from another folder (or from the
// same folder trained again) is refused: {dir, policy_hash, learner_hash, compensating}. A null
// node for an empty source (a run from a gait: its fingerprint stays as it was).
YAML::Node finetuneFingerprint(const FinetuneSource& from);

}  // namespace asc_fish

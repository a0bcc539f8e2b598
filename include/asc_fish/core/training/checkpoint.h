#pragma once
// A training run's checkpoint (checkpoint/ in its results folder, docs/trainer.md): what identifies
// the run (its fingerprint), and the end of a phase on disk.
#include <functional>
#include <string>
#include <vector>

#include "asc_fish/core/cpg/cpg_params.h"
#include "asc_fish/core/episode/task.h"
#include "asc_fish/core/training/adversarial_schedule.h"
#include "asc_fish/core/training/results_io.h"

namespace YAML {
class Node;
}

namespace asc_fish {

// 4: one format for both backends; the fingerprint is the map `run`, not a string.
constexpr int kCheckpointFormat = 4;

// What a resumed run must share with the run that wrote the checkpoint: the backend, the whole
// training config (trainConfigToYaml), the task, the initial gait, the model's hash (empty: no model,
// a real fish) and, with randomisation, the hash of that file's text and the phases it randomises
// (randomised_phases).
YAML::Node runFingerprint(const std::string& backend, const TrainConfig& config, const TaskSpec& task,
                          const CpgParams& initial, const std::string& model_hash);
// The first key in which two fingerprints differ, dotted ("config.es.learning_rate"), with both
// values ("config.es.learning_rate is 0.05 there and 0.02 here"); empty when they agree.
std::string fingerprintDifference(const YAML::Node& there, const YAML::Node& here);

// 64-bit FNV-1a of bytes, as 16 hex digits; of a file's bytes (throws std::invalid_argument naming
// an unreadable file).
std::string contentHash(const std::string& bytes);
std::string fileHash(const std::string& path);

// The checkpoint/state.yaml in dir, or a null node when there is none. Refuses (std::runtime_error,
// saying what to do) a checkpoint of another run, naming the first key of the fingerprint that
// differs, then one of this run in another format.
YAML::Node readPhaseCheckpoint(const std::string& dir, const YAML::Node& fingerprint);
// The checkpoint's episodes.csv, which must hold the `episodes` rows state.yaml counts.
std::vector<EpisodeRow> readCheckpointRows(const std::string& dir, long episodes);

// The end of a phase on disk. `state` is the checkpoint's state.yaml; with save_learner (the
// compensator has learnt) the whole learner goes to checkpoint/learner_<completed>.bin first and
// `state` names it. Then checkpoint/episodes.csv, then state.yaml, atomically and last: it is the
// commit point, so a run killed mid-write resumes from the previous checkpoint. Older learner
// files and the phase-start learners are removed; the results' cpg_params.yaml, policy.bin (with
// save_policy) and episodes.csv follow.
using SaveFileFn = std::function<void(const std::string& path)>;
void writePhaseCheckpoint(const std::string& dir, YAML::Node& state, int completed, const std::vector<EpisodeRow>& rows,
                          const CpgParams& params, const std::string& phase_name, const SaveFileFn& save_learner,
                          const SaveFileFn& save_policy);

}  // namespace asc_fish

#pragma once
// The compensator config a learner checkpoint was made with (learner file version 2 holds it after
// the policy), so whoever loads the file can learn exactly as its writer would: the trainer builds
// the learner in the core and the sac_compensator node takes the file's observation, mirror, prior,
// sizes and hyper-parameters instead of its own parameters (docs/sac.md, "setup_learner").
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "asc_fish/core/learning/compensator.h"
#include "asc_fish/core/util/binary_io.h"

namespace asc_fish {

// Every field of `c`, in a fixed order (the learner file's config block).
void putCompensatorConfig(BinaryWriter& w, const CompensatorConfig& c);
// Reads what putCompensatorConfig wrote in a learner file of `version` (2: no exploration_correlation,
// read as 0); throws std::runtime_error (naming the file) when truncated.
CompensatorConfig getCompensatorConfig(BinaryReader& r, std::uint32_t version);

// The config a learner file holds; std::nullopt for a version 1 file (written before it held one).
// Throws std::runtime_error naming the file when it is not a learner file or is corrupted.
std::optional<CompensatorConfig> readLearnerConfig(const std::string& path);

// The first field in which a and b differ, as "field a-value / b-value" (empty: none). The seed is
// not compared: a loaded learner goes on with the file's random stream whatever its seed was.
std::string compensatorConfigDifference(const CompensatorConfig& a, const CompensatorConfig& b);

// A one-line description for messages: algorithm, observation, mirror, prior, K_l, lr, sizes and
// (when not 0) the exploring noise's correlation.
std::string describeCompensatorConfig(const CompensatorConfig& c);

// What a learner (config `own`, learning or not) does with a learner file of config `file`: learning,
// a file of another config is refused (std::runtime_error naming both configs and the field that
// differs), since its buffer and updates belong to its own; not learning, it takes the file's
// (returned). A version 1 file (no config) is taken as the learner's own.
CompensatorConfig adoptedLearnerConfig(const CompensatorConfig& own, const std::optional<CompensatorConfig>& file,
                                       bool learning, const std::string& path);

// The learner file to hand to a node that adopts a file's config (sac_compensator's setup_learner)
// so that it learns as a learner of config `own` that loads `path` would in process (which keeps
// its own config and takes the file's learning state): `path` itself when its config is `own`'s,
// else `to`, written with `path`'s learning state and `own`'s config (a fine-tune's start, trained
// with another schedule). Throws std::runtime_error naming the file that does not fit or cannot
// be written.
std::string learnerFileInConfig(const std::string& path, const CompensatorConfig& own, const std::string& to);

}  // namespace asc_fish

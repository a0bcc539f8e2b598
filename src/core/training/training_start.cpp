#include "asc_fish/core/training/training_start.h"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <stdexcept>

#include "asc_fish/core/cpg/random_gait.h"
#include "asc_fish/core/training/checkpoint.h"
#include "asc_fish/core/training/results_io.h"

namespace asc_fish {
namespace fs = std::filesystem;

FinetuneSource finetuneSource(const std::string& dir, CpgParams* cpg) {
  FinetuneSource s;
  s.dir = fs::absolute(dir).lexically_normal().string();
  if (s.dir.size() > 1 && s.dir.back() == '/') s.dir.pop_back();
  const fs::path d(s.dir);
  const auto refuse = [&](const std::string& why) {
    throw std::invalid_argument("init folder '" + dir + "' " + why);
  };
  if (!fs::is_directory(d)) refuse("is not a folder");
  if (!fs::exists(d / "cpg_params.yaml")) {
    refuse("has no cpg_params.yaml: it is not a results folder (train_asc --results writes one)");
  }
  if (!fs::exists(d / "summary.json")) refuse("has no summary.json: its training has not finished");
  try {
    s.compensating = readFinalUsesCompensator(s.dir);
  } catch (const std::exception& e) {
    refuse(std::string("has a summary.json that cannot be used: ") + e.what());
  }
  if (fs::exists(d / "policy.bin")) s.policy_file = (d / "policy.bin").string();
  if (s.compensating && s.policy_file.empty()) {
    refuse("has no policy.bin, and its summary.json says its final controller uses the compensator");
  }
  const fs::path state = d / "checkpoint" / "state.yaml";
  if (!s.policy_file.empty() && fs::exists(state)) {
    try {
      const YAML::Node learner = YAML::LoadFile(state.string())["learner"];
      if (learner && fs::exists(d / "checkpoint" / learner.as<std::string>())) {
        s.learner_file = (d / "checkpoint" / learner.as<std::string>()).string();
      }
    } catch (const YAML::Exception& e) {
      refuse(std::string("has a checkpoint/state.yaml that does not parse: ") + e.what());
    }
  }
  if (cpg) *cpg = loadCpgParams((d / "cpg_params.yaml").string());
  return s;
}

TrainingStart trainingStart(const std::string& init, std::uint64_t training_seed) {
  TrainingStart t;
  // The gait names first: a folder called "hand" in the working directory does not change them.
  const bool gait_name = init == "hand" || init == "random" || init.rfind("random:", 0) == 0;
  if (!gait_name && !init.empty() && fs::is_directory(init)) {
    t.from = finetuneSource(init, &t.cpg);
  } else {
    t.cpg = initialGait(init, training_seed);
  }
  return t;
}

YAML::Node finetuneFingerprint(const FinetuneSource& from) {
  if (from.empty()) return YAML::Node();
  YAML::Node n;
  n["dir"] = from.dir;
  n["policy_hash"] = from.policy_file.empty() ? std::string() : fileHash(from.policy_file);
  n["learner_hash"] = from.learner_file.empty() ? std::string() : fileHash(from.learner_file);
  n["compensating"] = from.compensating;
  return n;
}

}  // namespace asc_fish

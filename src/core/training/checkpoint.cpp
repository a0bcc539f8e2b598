#include "asc_fish/core/training/checkpoint.h"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "asc_fish/core/sim/world_randomiser.h"
#include "asc_fish/core/util/atomic_file.h"

namespace asc_fish {
namespace fs = std::filesystem;
namespace {

using Flat = std::vector<std::pair<std::string, std::string>>;

// Every scalar of a node under its dotted key, in document order.
void flatten(const YAML::Node& n, const std::string& key, Flat* out) {
  if (n.IsMap()) {
    for (const auto& kv : n) flatten(kv.second, (key.empty() ? "" : key + ".") + kv.first.as<std::string>(), out);
  } else if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i) flatten(n[i], key + "[" + std::to_string(i) + "]", out);
  } else {
    out->emplace_back(key, n.IsNull() ? "~" : n.Scalar());
  }
}

// A number as its shortest round-trip form (the emitter writes 17 digits: 0.050000000000000003).
std::string show(const std::string& scalar) {
  double v = 0.0;
  const char* end = scalar.data() + scalar.size();
  const auto parsed = std::from_chars(scalar.data(), end, v);
  if (scalar.empty() || parsed.ec != std::errc() || parsed.ptr != end) return scalar;
  char buf[64];
  return std::string(buf, std::to_chars(buf, buf + sizeof(buf), v).ptr);
}

std::string emit(const YAML::Node& n) {
  YAML::Emitter out;
  out << n;
  return out.c_str();
}

}  // namespace

std::string contentHash(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ULL;
  for (const unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string fileHash(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::invalid_argument("file '" + path + "' cannot be read");
  std::ostringstream s;
  s << f.rdbuf();
  return contentHash(s.str());
}

YAML::Node runFingerprint(const std::string& backend, const TrainConfig& config, const TaskSpec& task,
                          const CpgParams& initial, const std::string& model_hash) {
  YAML::Node n;
  n["backend"] = backend;
  n["config"] = trainConfigToYaml(config);
  TaskSpec episodes = task;
  episodes.train_config.clear();  // what trains the task is the config above, not the task's episodes
  n["task"] = YAML::Load(taskSpecToYaml(episodes));
  n["initial"] = YAML::Load(cpgParamsToYaml(initial));
  n["model_hash"] = model_hash;
  // Spelt out before the file's hash: a refused resume then names it. Only when randomised, so a
  // nominal run's fingerprint (and its checkpoints) stay as they were.
  if (!config.randomisation.empty()) {
    n["randomised_phases"] = toString(loadRandomisationConfig(config.randomisation).phases);
  }
  n["randomisation_hash"] = config.randomisation.empty() ? std::string() : fileHash(config.randomisation);
  // Through text and back, as the checkpoint's copy went: both sides compare the emitted scalars.
  return YAML::Load(emit(n));
}

std::string fingerprintDifference(const YAML::Node& there, const YAML::Node& here) {
  Flat a, b;
  flatten(there, "", &a);
  flatten(here, "", &b);
  const std::map<std::string, std::string> old(a.begin(), a.end());
  for (const auto& [key, value] : b) {
    const auto it = old.find(key);
    if (it == old.end()) return key + " is missing there and " + show(value) + " here";
    if (it->second != value) return key + " is " + show(it->second) + " there and " + show(value) + " here";
  }
  const std::map<std::string, std::string> now(b.begin(), b.end());
  for (const auto& [key, value] : a) {
    if (!now.count(key)) return key + " is " + show(value) + " there and missing here";
  }
  return "";
}

YAML::Node readPhaseCheckpoint(const std::string& dir, const YAML::Node& fingerprint) {
  const std::string state_path = (fs::path(dir) / "checkpoint/state.yaml").string();
  if (!fs::exists(state_path)) return YAML::Node();
  YAML::Node state;
  try {
    state = YAML::LoadFile(state_path);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error("cannot read checkpoint '" + state_path + "': " + e.what());
  }
  // Another run's checkpoint is named as such whatever its format; this run's in an older format
  // (before format 4 the fingerprint was a string) cannot be resumed.
  if (state["run"] && state["run"].IsMap()) {
    const std::string diff = fingerprintDifference(state["run"], fingerprint);
    if (!diff.empty()) {
      throw std::runtime_error("results folder '" + dir + "' holds a checkpoint of another run (" + diff +
                               "): give another results_dir or delete it");
    }
  }
  if (!state["run"] || !state["format"] || state["format"].as<int>() != kCheckpointFormat) {
    throw std::runtime_error("checkpoint '" + state_path + "' has another format version (an older asc_fish wrote "
                             "it): give another results_dir or delete it");
  }
  return state;
}

std::vector<EpisodeRow> readCheckpointRows(const std::string& dir, long episodes) {
  std::vector<EpisodeRow> rows = readEpisodesCsv((fs::path(dir) / "checkpoint/episodes.csv").string(), episodes);
  if (static_cast<long>(rows.size()) != episodes) {
    throw std::runtime_error("checkpoint episodes.csv holds fewer rows than state.yaml counts");
  }
  return rows;
}

void writePhaseCheckpoint(const std::string& dir, YAML::Node& state, int completed, const std::vector<EpisodeRow>& rows,
                          const CpgParams& params, const std::string& phase_name, const SaveFileFn& save_learner,
                          const SaveFileFn& save_policy) {
  const auto path = [&dir](const std::string& name) { return (fs::path(dir) / name).string(); };
  if (save_learner) {
    const std::string learner = "learner_" + std::to_string(completed) + ".bin";
    save_learner(path("checkpoint/" + learner));
    state["learner"] = learner;
  }
  writeEpisodesCsv(path("checkpoint/episodes.csv"), rows);
  writeFileAtomically(path("checkpoint/state.yaml"), emit(state) + "\n");
  for (const auto& entry : fs::directory_iterator(path("checkpoint"))) {
    const std::string name = entry.path().filename().string();
    const bool old_learner =
        name.rfind("learner_", 0) == 0 && (!state["learner"] || name != state["learner"].as<std::string>());
    // Another MPI rank's phase-start learner (".rank<N>") is its own to remove: that rank may be
    // writing it at this moment, already in the next phase while this one checkpoints the last.
    const bool phase_start =
        name.rfind("phase_start_learner_", 0) == 0 && name.find(".rank") == std::string::npos;
    if (old_learner || phase_start) fs::remove(entry.path());
  }
  saveCpgParams(path("cpg_params.yaml"), params, "CPG parameters after phase " + phase_name);
  if (save_policy) save_policy(path("policy.bin"));
  writeEpisodesCsv(path("episodes.csv"), rows);
}

}  // namespace asc_fish

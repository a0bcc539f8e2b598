#pragma once
// The files of a results folder and of its checkpoint that hold episodes and metrics
// (docs/formats.md): episodes.csv rows, metrics as JSON (summary.json) and as YAML (state.yaml).
#include <string>
#include <vector>

#include "asc_fish/core/episode/episode_metrics.h"
#include "asc_fish/core/training/adversarial_schedule.h"

namespace YAML {
class Node;
}

namespace asc_fish {

// One row of episodes.csv (docs/formats.md).
struct EpisodeRow {
  long episode = 0;
  std::string phase;
  int round = 0;
  Module module = Module::kCpg;
  EpisodeMetrics metrics;
  double fitness = 0.0;  // what the phase optimised (ES: mean reward per tick; compensator: return)
};

// One verification episode of a phase's controller (verification.csv, docs/formats.md): in the
// nominal world (world -1; repeat 1..verify_repeats) or in verification world `world` (repeat 1).
struct VerificationRow {
  std::string phase;
  int world = -1;
  int repeat = 1;
  EpisodeMetrics metrics;
};

// An evaluation that may not have run yet (after_es0 before phase es0 ends).
struct EvaluationSet {
  bool present = false;
  EpisodeMetrics metrics;
};

// What ES maximises for an episode: EpisodeMetrics::score, the mean reward per tick (eq. 7
// averaged over the episode). With the speed cap v_o this is the paper's "as fast as v_o, then as
// little power as possible"; the return (a sum) would reward slow swimming that arrives just
// before the time limit.
double esFitness(const EpisodeMetrics& m);

void writeEpisodesCsv(const std::string& path, const std::vector<EpisodeRow>& rows);
// Up to max_rows rows of an episodes.csv written by writeEpisodesCsv (throws on a truncated row).
std::vector<EpisodeRow> readEpisodesCsv(const std::string& path, long max_rows);
void writeVerificationCsv(const std::string& path, const std::vector<VerificationRow>& rows);
std::string metricsJson(const EpisodeMetrics& m);
// A number as summary.json writes it (10 significant digits; JSON has no infinities, so names).
std::string jsonNumber(double v);
// The same with a non-finite value as null: what the path and family summaries write.
std::string jsonNumberOrNull(double v);
// A results folder's summary.json (train_asc's or train_path's; JSON is read as YAML). Throws
// std::runtime_error naming the folder when it has none, and the file when it does not parse.
YAML::Node readSummaryJson(const std::string& results_dir);
// summary.json's "final_uses_compensator": false when the best verified controller of the training
// was the CPG alone (policy.bin then holds the last trained policy, not part of the result). Throws
// as readSummaryJson, and naming the key when it is missing or not true/false.
bool readFinalUsesCompensator(const std::string& results_dir);
// Metrics in a checkpoint's state.yaml, and back.
YAML::Node metricsYaml(const EpisodeMetrics& m);
EpisodeMetrics metricsFromYaml(const YAML::Node& n);

}  // namespace asc_fish

#pragma once
// AdversarialSchedule: the phases of Adversarial Structured Control training (paper III-B, Fig. 2).
// Phase 0 optimises the CPG with ES, compensator off. Each later round k = 1..rounds first freezes the
// CPG and trains the compensator (phase "sac<k>" or "ddpg<k>"), then freezes the compensator, which
// acts on its mean, and runs ES on the CPG again (phase "es<k>"). Every training episode is counted.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "asc_fish/core/learning/compensator.h"
#include "asc_fish/core/cpg/evolution_strategy.h"

namespace YAML {
class Node;
}

namespace asc_fish {

struct RolloutStart;

struct TrainConfig {
  // "asc": the schedule above. "compensator_only": the baseline of one compensator phase of
  // compensator_episodes episodes and no ES (the caller gives a CPG at rest, e.g. zero amplitude,
  // and a compensator scale as wide as the joints: SAC alone, no CPG).
  std::string mode = "asc";
  int rounds = 3;                  // >= 0 adversarial rounds after phase 0
  int es0_generations = 30;        // phase 0
  int es_generations = 6;          // each later ES phase
  // Phase es0's optimiser: "es" the paper's mirrored-sampling ES alone; "scan": CpgSearch's
  // structured scan (frequency x lag, amplitude x offset, refinement; 3 generations of es0's
  // budget) and then the same ES from the best point found. Later ES phases are always "es".
  std::string es0_search = "es";
  int compensator_episodes = 20;   // each compensator phase
  int updates_per_tick = 1;        // compensator gradient steps per control tick while it learns
  EvolutionStrategy::Options es;   // population, sigma, learning rate, ... (seed and threads below)
  CompensatorConfig compensator;   // algorithm, K_l, sizes, lr ... (obs/act sizes are the fish's)
  std::uint64_t seed = 1;
  int threads = 2;                 // ES evaluation threads
  // A randomisation file (config/randomisation.yaml layout; relative to the train config's folder)
  // or empty: every training episode in the nominal world. In process only: each ES generation runs
  // in one world drawn from (seed, episode count), shared by its whole population so the ranking
  // compares parameters, not worlds; each compensator episode in its own. Verification and the
  // results' episodes stay nominal.
  std::string randomisation;
  // Verification of each phase's controller in the nominal world and in verify_worlds worlds drawn
  // from the randomisation file (all its quantities, whatever its `phases`; the same worlds for every
  // phase): the best verified is the one reaching the target in most of them, then the best mean
  // score. 0: the nominal world alone. > 0 needs a randomisation file (Trainer refuses otherwise).
  int verify_worlds = 0;
  // Episodes of each verification in the nominal world, for a backend whose episodes differ from run
  // to run (EpisodeBackend::deterministicEvaluation() false: a fish in a tank, its start where the
  // swim back left it, its tracker noisy): the verdict counts how many reached the target and
  // averages the score. In process the nominal episode is the same every time: one runs. In [1, 16].
  int verify_repeats = 1;
  // Compensator episodes collected at a time (docs/trainer.md, "Collectors"): 1, one episode
  // learning as it runs (the paper's, the node's); K > 1: K episodes at a time explore with one
  // snapshot of the policy in their own worlds (in threads), then their transitions go to the
  // learner in episode order and it updates as often as it would have during them. In process only.
  int compensator_collectors = 1;
  // Every training episode steered on what the rehearsal tank's tracker sees (Rollout::Options::
  // tracking: its 25 Hz, noise, latency and dropouts, through tracker_odom's estimate), a draw of its
  // own from (seed, episode count), shared by an ES generation's population like its world. The
  // verification and the results' episodes stay on the truth. In process only.
  bool tracker = false;
  // Every episode goes on from this state (a path's segment: where the previous segment reached its
  // waypoint; PathTrainer) instead of the task's start at rest. Not in a config file; null: at rest.
  std::shared_ptr<const RolloutStart> start;
  // Throws std::invalid_argument naming the field and value.
  void validate() const;
  // The run's seed is also ES's and the compensator's, and the ES threads are the run's: set them
  // together (a command line's --seed / --threads), so no copy is left behind.
  void setSeed(std::uint64_t s);
  void setThreads(int n);
};

// YAML keys: rounds, es0_generations, es0_search, es_generations, compensator_episodes, updates_per_tick, seed,
// threads, randomisation, verify_worlds, verify_repeats, compensator_collectors, tracker, es: {population, sigma, learning_rate, weight_decay, sigma_decay, mirrored, rank_shaping},
// compensator: {algorithm, k_l, hidden, lr, batch_size, gamma, tau, update_after, random_steps,
// initial_alpha, auto_alpha, target_entropy, initial_log_std, exploration_noise, exploration_correlation,
// buffer_capacity, observation,
// course_weight, mirror (true: the actor is odd under the fish's mirror, CompensatorConfig::mirror),
// course_prior (G, rad per rad: the actor's mean starts as the course law -G * course error,
// CompensatorConfig::prior via coursePrior(); 0: off), prior_weight (CompensatorConfig::prior_weight)}.
// Unknown keys are refused, naming them.
TrainConfig trainConfigFromYaml(const YAML::Node& node, const std::string& origin);
// The file at `path`; a file may start from another with `base: FILE` (relative to its own folder)
// and hold only what differs (util/yaml_base.h: maps merged key by key, lists replaced, chains
// allowed, cycles refused). Each file of the chain is checked for unknown keys, naming it; the
// merged result is read and validated as one file. A `randomisation` file is relative to the folder
// of the file that names it.
TrainConfig loadTrainConfig(const std::string& path);
// Every field of the config under the keys above (plus the ES and compensator options that have
// no YAML key, and the three seeds), for the resume fingerprint. The thread counts are left out:
// a run's results do not depend on them (tested), so a run may resume with another.
YAML::Node trainConfigToYaml(const TrainConfig& config);

enum class Module { kCpg, kCompensator };
const char* toString(Module module);

struct Phase {
  std::string name;       // es0, sac1, es1, sac2, ...
  Module module = Module::kCpg;
  int round = 0;
  int units = 0;          // ES generations, or compensator episodes
  long episodes = 0;      // training episodes this phase uses
};

// Evaluations per ES generation: the population plus the mean when it is evaluated.
long episodesPerGeneration(const EvolutionStrategy::Options& es);
std::vector<Phase> buildSchedule(const TrainConfig& config);
long plannedEpisodes(const std::vector<Phase>& phases);
// CpgSearch scan stages of an ES phase: 3 for es0 with es0_search "scan", else 0 (ES alone).
int esScanStages(const TrainConfig& config, const Phase& phase);

}  // namespace asc_fish

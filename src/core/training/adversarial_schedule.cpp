#include "asc_fish/core/training/adversarial_schedule.h"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <set>
#include <sstream>
#include <stdexcept>

#include "asc_fish/core/learning/compensator_observation.h"
#include "asc_fish/core/util/yaml_base.h"
#include "asc_fish/core/util/yaml_file.h"

namespace asc_fish {
namespace {

template <typename T>
void fail(const std::string& field, const T& value, const std::string& why) {
  std::ostringstream msg;
  msg << "training config: " << field << " = " << value << " " << why;
  throw std::invalid_argument(msg.str());
}

template <typename T>
void read(const YAML::Node& node, const char* key, T* out, const std::string& where) {
  if (!node[key]) return;
  try {
    *out = node[key].as<T>();
  } catch (const YAML::Exception&) {
    throw std::invalid_argument(where + ": key '" + key + "' has the wrong type");
  }
}

// The keys a training config may hold, at the top and in its es and compensator maps: a misspelt
// one is refused naming the file that holds it (each file of a base chain is checked on its own).
void refuseUnknownTrainKeys(const YAML::Node& node, const std::string& origin) {
  if (!node.IsMap()) return;
  refuseUnknownKeys<std::invalid_argument>(node, {"mode", "rounds", "es0_generations", "es0_search", "es_generations", "compensator_episodes", "updates_per_tick", "randomisation", "verify_worlds", "verify_repeats",
                       "compensator_collectors", "tracker", "seed", "threads", "es", "compensator"},
                origin);
  if (const YAML::Node es = node["es"]; es && es.IsMap())
    refuseUnknownKeys<std::invalid_argument>(es, {"population", "sigma", "learning_rate", "weight_decay", "sigma_decay", "sigma_min",
                       "mirrored", "rank_shaping", "evaluate_mean"},
                  origin + ": es");
  if (const YAML::Node k = node["compensator"]; k && k.IsMap())
    refuseUnknownKeys<std::invalid_argument>(k, {"algorithm", "k_l", "hidden", "lr", "batch_size", "gamma", "tau", "update_after",
                      "random_steps", "initial_alpha", "auto_alpha", "target_entropy", "initial_log_std", "exploration_noise",
                      "exploration_correlation", "buffer_capacity", "observation", "course_weight", "mirror", "course_prior", "prior_weight"},
                  origin + ": compensator");
}

}  // namespace

void TrainConfig::validate() const {
  if (mode != "asc" && mode != "compensator_only") fail("mode", mode, "must be 'asc' or 'compensator_only'");
  if (rounds < 0 || rounds > 50) fail("rounds", rounds, "must be in [0, 50]");
  if (verify_worlds < 0 || verify_worlds > 64) fail("verify_worlds", verify_worlds, "must be in [0, 64]");
  if (verify_repeats < 1 || verify_repeats > 16) fail("verify_repeats", verify_repeats, "must be in [1, 16]");
  if (compensator_collectors < 1 || compensator_collectors > 256)
    fail("compensator_collectors", compensator_collectors, "must be in [1, 256]");
  if (es0_generations < 1 || es0_generations > 10000) fail("es0_generations", es0_generations, "must be in [1, 10000]");
  if (es0_search != "es" && es0_search != "scan") fail("es0_search", "'" + es0_search + "'", "must be 'es' or 'scan'");
  if (mode == "asc" && es0_search == "scan" && es0_generations <= 3)
    fail("es0_generations", es0_generations, "must be > 3 with es0_search 'scan' (its 3 scan generations come first)");
  if (rounds > 0 && (es_generations < 1 || es_generations > 10000))
    fail("es_generations", es_generations, "must be in [1, 10000]");
  if ((rounds > 0 || mode == "compensator_only") && (compensator_episodes < 1 || compensator_episodes > 100000))
    fail("compensator_episodes", compensator_episodes, "must be in [1, 100000]");
  if (updates_per_tick < 0 || updates_per_tick > 100) fail("updates_per_tick", updates_per_tick, "must be in [0, 100]");
  if (threads < 1 || threads > 256) fail("threads", threads, "must be in [1, 256]");
  if (es.population < 2 || es.population > 10000) fail("es.population", es.population, "must be in [2, 10000]");
  if (es.mirrored && es.population % 2) fail("es.population", es.population, "must be even with mirrored sampling");
  if (!(es.sigma > 0.0 && es.sigma <= 1.0)) fail("es.sigma", es.sigma, "must be in (0, 1]");
  if (!(es.learning_rate > 0.0 && es.learning_rate <= 1.0)) fail("es.learning_rate", es.learning_rate, "must be in (0, 1]");
  compensator.validate();
}

TrainConfig trainConfigFromYaml(const YAML::Node& node, const std::string& origin) {
  TrainConfig c;
  bool mirror = false;  // compensator.mirror: the signs follow from the observation, read below
  double course_prior = 0.0;  // compensator.course_prior: the weights follow from it, the observation and K_l
  double prior_weight = 0.0;  // compensator.prior_weight: checked with the prior, below
  c.compensator.obs_dim = kCompensatorObsDim;
  c.compensator.act_dim = kNumJoints;
  if (!node || !node.IsMap()) throw std::invalid_argument(origin + ": a training config must be a YAML map");
  refuseUnknownTrainKeys(node, origin);
  read(node, "mode", &c.mode, origin);
  read(node, "rounds", &c.rounds, origin);
  read(node, "es0_generations", &c.es0_generations, origin);
  read(node, "es_generations", &c.es_generations, origin);
  read(node, "es0_search", &c.es0_search, origin);
  read(node, "randomisation", &c.randomisation, origin);
  read(node, "verify_worlds", &c.verify_worlds, origin);
  read(node, "verify_repeats", &c.verify_repeats, origin);
  read(node, "compensator_collectors", &c.compensator_collectors, origin);
  read(node, "tracker", &c.tracker, origin);
  if (!c.randomisation.empty() && c.randomisation.front() != '/') {
    const std::string::size_type slash = origin.find_last_of('/');
    if (slash != std::string::npos)
      c.randomisation = std::filesystem::path(origin.substr(0, slash + 1) + c.randomisation).lexically_normal().string();
  }
  read(node, "compensator_episodes", &c.compensator_episodes, origin);
  read(node, "updates_per_tick", &c.updates_per_tick, origin);
  read(node, "seed", &c.seed, origin);
  read(node, "threads", &c.threads, origin);
  if (const YAML::Node es = node["es"]) {
    const std::string where = origin + ": es";
    read(es, "population", &c.es.population, where);
    read(es, "sigma", &c.es.sigma, where);
    read(es, "learning_rate", &c.es.learning_rate, where);
    read(es, "weight_decay", &c.es.weight_decay, where);
    read(es, "sigma_decay", &c.es.sigma_decay, where);
    read(es, "sigma_min", &c.es.sigma_min, where);
    read(es, "mirrored", &c.es.mirrored, where);
    read(es, "rank_shaping", &c.es.rank_shaping, where);
    read(es, "evaluate_mean", &c.es.evaluate_mean, where);
  }
  if (const YAML::Node k = node["compensator"]) {
    const std::string where = origin + ": compensator";
    read(k, "algorithm", &c.compensator.algorithm, where);
    read(k, "k_l", &c.compensator.action_scale, where);
    read(k, "hidden", &c.compensator.hidden_sizes, where);
    read(k, "lr", &c.compensator.lr, where);
    read(k, "batch_size", &c.compensator.batch_size, where);
    read(k, "gamma", &c.compensator.gamma, where);
    read(k, "tau", &c.compensator.tau, where);
    read(k, "update_after", &c.compensator.update_after, where);
    read(k, "random_steps", &c.compensator.random_steps, where);
    read(k, "initial_alpha", &c.compensator.initial_alpha, where);
    read(k, "auto_alpha", &c.compensator.auto_alpha, where);
    read(k, "target_entropy", &c.compensator.target_entropy, where);
    if (k["initial_log_std"]) {
      double v = 0.0;
      read(k, "initial_log_std", &v, where);
      c.compensator.initial_log_std = v;
    }
    read(k, "exploration_noise", &c.compensator.exploration_noise, where);
    read(k, "exploration_correlation", &c.compensator.exploration_correlation, where);
    read(k, "buffer_capacity", &c.compensator.buffer_capacity, where);
    read(k, "observation", &c.compensator.observation, where);
    read(k, "course_weight", &c.compensator.course_weight, where);
    read(k, "mirror", &mirror, where);
    read(k, "course_prior", &course_prior, where);
    read(k, "prior_weight", &prior_weight, where);
  }
  c.setSeed(c.seed);
  c.setThreads(c.threads);
  c.validate();
  c.compensator.obs_dim = observationDim(c.compensator.observation);
  if (mirror) {
    c.compensator.mirror = mirrorSigns(c.compensator.observation);
    try {
      c.compensator.validate();
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(origin + ": compensator.mirror: " + e.what());
    }
  }
  if (course_prior != 0.0) {
    try {
      c.compensator.prior = coursePrior(c.compensator.observation, course_prior, c.compensator.action_scale);
      c.compensator.validate();
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(origin + ": compensator.course_prior: " + e.what());
    }
  }
  if (prior_weight != 0.0) {
    c.compensator.prior_weight = prior_weight;
    try {
      c.compensator.validate();
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(origin + ": compensator.prior_weight: " + e.what());
    }
  }
  return c;
}

void TrainConfig::setSeed(std::uint64_t s) { seed = es.seed = compensator.seed = s; }

void TrainConfig::setThreads(int n) { threads = es.threads = n; }

TrainConfig loadTrainConfig(const std::string& path) {
  return trainConfigFromYaml(loadYamlWithBase(path, "training config", refuseUnknownTrainKeys, {"randomisation"}), path);
}

YAML::Node trainConfigToYaml(const TrainConfig& c) {
  YAML::Node n;
  n["mode"] = c.mode;
  n["rounds"] = c.rounds;
  n["es0_generations"] = c.es0_generations;
  n["es0_search"] = c.es0_search;
  n["es_generations"] = c.es_generations;
  n["compensator_episodes"] = c.compensator_episodes;
  n["updates_per_tick"] = c.updates_per_tick;
  n["seed"] = c.seed;
  n["randomisation"] = c.randomisation;
  // Only when set: the fingerprints of earlier runs (without it) stay as they were.
  if (c.verify_worlds != 0) n["verify_worlds"] = c.verify_worlds;
  if (c.verify_repeats != 1) n["verify_repeats"] = c.verify_repeats;
  if (c.compensator_collectors != 1) n["compensator_collectors"] = c.compensator_collectors;
  if (c.tracker) n["tracker"] = true;
  YAML::Node es;
  es["population"] = c.es.population;
  es["sigma"] = c.es.sigma;
  es["learning_rate"] = c.es.learning_rate;
  es["adam_beta1"] = c.es.adam_beta1;
  es["adam_beta2"] = c.es.adam_beta2;
  es["adam_epsilon"] = c.es.adam_epsilon;
  es["weight_decay"] = c.es.weight_decay;
  es["sigma_decay"] = c.es.sigma_decay;
  es["sigma_min"] = c.es.sigma_min;
  es["learning_rate_decay"] = c.es.learning_rate_decay;
  es["mirrored"] = c.es.mirrored;
  es["rank_shaping"] = c.es.rank_shaping;
  es["evaluate_mean"] = c.es.evaluate_mean;
  es["seed"] = c.es.seed;
  n["es"] = es;
  const CompensatorConfig& k = c.compensator;
  YAML::Node comp;
  comp["algorithm"] = k.algorithm;
  comp["observation"] = k.observation;
  comp["course_weight"] = k.course_weight;
  comp["obs_dim"] = k.obs_dim;
  comp["act_dim"] = k.act_dim;
  comp["hidden"] = k.hidden_sizes;
  comp["k_l"] = k.action_scale;
  comp["lr"] = k.lr;
  comp["batch_size"] = k.batch_size;
  comp["gamma"] = k.gamma;
  comp["tau"] = k.tau;
  comp["buffer_capacity"] = k.buffer_capacity;
  comp["update_after"] = k.update_after;
  comp["random_steps"] = k.random_steps;
  comp["initial_alpha"] = k.initial_alpha;
  comp["auto_alpha"] = k.auto_alpha;
  comp["target_entropy"] = k.target_entropy;
  // Only when set, as verify_worlds: earlier runs' fingerprints stay as they were.
  if (k.initial_log_std) comp["initial_log_std"] = *k.initial_log_std;
  if (!k.mirror.empty()) comp["mirror"] = k.mirror;
  if (!k.prior.empty()) comp["prior"] = k.prior;
  if (k.prior_weight != 0.0) comp["prior_weight"] = k.prior_weight;
  if (k.exploration_correlation != 0.0) comp["exploration_correlation"] = k.exploration_correlation;
  comp["exploration_noise"] = k.exploration_noise;
  comp["seed"] = k.seed;
  n["compensator"] = comp;
  return n;
}

const char* toString(Module module) { return module == Module::kCpg ? "cpg" : "compensator"; }

long episodesPerGeneration(const EvolutionStrategy::Options& es) {
  return es.population + (es.evaluate_mean ? 1 : 0);
}

std::vector<Phase> buildSchedule(const TrainConfig& config) {
  std::vector<Phase> phases;
  if (config.mode == "compensator_only") {
    phases.push_back({config.compensator.algorithm + "0", Module::kCompensator, 0, config.compensator_episodes,
                      config.compensator_episodes});
    return phases;
  }
  const long per_gen = episodesPerGeneration(config.es);
  phases.push_back({"es0", Module::kCpg, 0, config.es0_generations, config.es0_generations * per_gen});
  for (int r = 1; r <= config.rounds; ++r) {
    phases.push_back({config.compensator.algorithm + std::to_string(r), Module::kCompensator, r,
                      config.compensator_episodes, config.compensator_episodes});
    phases.push_back({"es" + std::to_string(r), Module::kCpg, r, config.es_generations,
                      config.es_generations * per_gen});
  }
  return phases;
}

long plannedEpisodes(const std::vector<Phase>& phases) {
  long n = 0;
  for (const Phase& p : phases) n += p.episodes;
  return n;
}

int esScanStages(const TrainConfig& config, const Phase& phase) {
  return phase.module == Module::kCpg && phase.round == 0 && config.es0_search == "scan" ? 3 : 0;
}

}  // namespace asc_fish

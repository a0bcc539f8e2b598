#include "asc_fish/core/training/graph_trainer.h"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "asc_fish/core/learning/compensator_observation.h"
#include "asc_fish/core/cpg/cpg_search.h"
#include "asc_fish/core/cpg/evolution_strategy.h"
#include <limits>

namespace asc_fish {
namespace fs = std::filesystem;
namespace {

// 2: the checkpoint holds the compensator's whole learner (learner_N.bin), not only its policy.
constexpr int kGraphCheckpointFormat = 2;

}  // namespace

GraphTrainer::GraphTrainer(EpisodeBackend& backend, const TaskSpec& task, const TrainConfig& config,
                           const CpgParams& initial, const std::string& results_dir)
    : backend_(backend), task_(task), config_(config), dir_(results_dir), initial_(initial), params_(initial) {
  task_.validate();
  config_.validate();
  initial_.validate();
  phases_ = buildSchedule(config_);
  fs::create_directories(path("checkpoint"));
  resumed_ = loadCheckpoint();
}

std::string GraphTrainer::path(const std::string& name) const { return (fs::path(dir_) / name).string(); }

double GraphTrainer::elapsed() const { return wall_before_ + (started_ > 0.0 ? steadySeconds() - started_ : 0.0); }

std::string GraphTrainer::fingerprint() const {
  // "graph|" first: an in-process checkpoint is not resumed by the graph backend, nor the reverse.
  std::ostringstream s;
  s << "graph|" << task_.name << "|" << task_.targets.size() << "|" << config_.rounds << "|"
    << config_.es0_generations << "|" << config_.es_generations << "|" << config_.compensator_episodes << "|"
    << config_.es.population << "|" << config_.es.sigma << "|" << config_.es0_search << "|" << config_.seed << "|" << cpgParamsToYaml(initial_);
  return s.str();
}

bool GraphTrainer::run(const TrainerProgressFn& progress, const std::atomic<bool>* stop,
                       const PhaseDoneFn& phase_done) {
  started_ = steadySeconds();
  auto pause = [&] {
    wall_before_ = elapsed();
    started_ = 0.0;
  };
  if (!initial_metrics_.present) {
    // The initial gait, open loop, before any training.
    backend_.setLearning(false);
    backend_.setCompensating(false);
    initial_metrics_.metrics = backend_.runEpisode(initial_);
    initial_metrics_.present = true;
  }
  while (completed_ < static_cast<int>(phases_.size())) {
    if (stop && *stop) {
      pause();
      return false;
    }
    const Phase& phase = phases_[completed_];
    if (phase.module == Module::kCpg) runEsPhase(phase, completed_, progress, stop);
    else runCompensatorPhase(phase, completed_, progress, stop);
    if (stop && *stop) {
      pause();
      if (!loadCheckpoint()) {
        rows_.clear();
        episodes_ = 0;
        params_ = initial_;
        compensator_trained_ = false;
        wall_before_ = 0.0;
      }
      return false;
    }
    if (phase.name == "es0") {
      after_es0_.metrics = backend_.runEpisode(params_);
      after_es0_.present = true;
    }
    ++completed_;
    writeCheckpoint();
    if (phase_done) phase_done(phase, params_, compensator_trained_ ? path("policy.bin") : "");
  }
  pause();
  writeResults();
  return true;
}

void GraphTrainer::addRow(const Phase& phase, const EpisodeMetrics& m, double fitness) {
  EpisodeRow row;
  row.episode = ++episodes_;
  row.phase = phase.name;
  row.round = phase.round;
  row.module = phase.module;
  row.metrics = m;
  row.fitness = fitness;
  rows_.push_back(row);
}

void GraphTrainer::report(const TrainerProgressFn& progress, const Phase& phase, int index, double score,
                          const EpisodeMetrics& m) const {
  if (progress) progress(trainerProgress(phase, index, phases_, episodes_, score, m, elapsed()));
}

void GraphTrainer::runEsPhase(const Phase& phase, int index, const TrainerProgressFn& progress,
                              const std::atomic<bool>* stop) {
  EvolutionStrategy::Options o = config_.es;
  o.seed = config_.seed * 1000003ULL + static_cast<std::uint64_t>(index);  // as AscTrainer
  o.threads = 1;
  CpgSearch search(params_.toVector(), o, esScanStages(config_, phase));  // as AscTrainer
  backend_.setLearning(false);
  backend_.setCompensating(compensator_trained_);
  for (int g = 0; g < phase.units; ++g) {
    const std::vector<Eigen::VectorXd> batch = search.ask();
    const std::size_t reported = search.scanning() ? batch.size() : static_cast<std::size_t>(o.population);
    std::vector<double> fitness;
    double gen_best = -std::numeric_limits<double>::infinity();
    EpisodeMetrics gen_best_metrics;
    for (const Eigen::VectorXd& x : batch) {
      if (stop && *stop) return;  // the generation is incomplete: the phase is dropped
      const EpisodeMetrics m = backend_.runEpisode(CpgParams::fromVector(x));
      const double f = esFitness(m);
      addRow(phase, m, f);
      fitness.push_back(f);
      if (fitness.size() <= reported && f > gen_best) {
        gen_best = f;
        gen_best_metrics = m;
      }
    }
    search.tell(fitness);
    report(progress, phase, index, gen_best, gen_best_metrics);
  }
  params_ = CpgParams::fromVector(search.best());
}

void GraphTrainer::runCompensatorPhase(const Phase& phase, int index, const TrainerProgressFn& progress,
                                       const std::atomic<bool>* stop) {
  backend_.setCompensating(true);
  backend_.setLearning(true);
  for (int e = 0; e < phase.units && !(stop && *stop); ++e) {
    const EpisodeMetrics m = backend_.runEpisode(params_);
    addRow(phase, m, m.total_reward);
    report(progress, phase, index, esFitness(m), m);
  }
  backend_.setLearning(false);
  compensator_trained_ = true;
}

void GraphTrainer::writeCheckpoint() {
  YAML::Node state;
  state["format"] = kGraphCheckpointFormat;
  state["backend"] = "graph";
  state["fingerprint"] = fingerprint();
  state["completed_phases"] = completed_;
  state["episodes"] = episodes_;
  state["wall_clock_s"] = elapsed();
  state["compensator_trained"] = compensator_trained_;
  state["cpg_params"] = YAML::Load(cpgParamsToYaml(params_));
  if (initial_metrics_.present) state["initial"] = metricsYaml(initial_metrics_.metrics);
  if (after_es0_.present) state["after_es0"] = metricsYaml(after_es0_.metrics);
  SaveFileFn save_learner, save_policy;
  if (compensator_trained_) {
    save_learner = [this](const std::string& p) { backend_.saveLearner(p); };
    save_policy = [this](const std::string& p) { backend_.savePolicy(p); };
  }
  writePhaseCheckpoint(dir_, state, completed_, rows_, params_, phases_[completed_ - 1].name, save_learner, save_policy);
}

bool GraphTrainer::loadCheckpoint() {
  const std::string another = "another backend, task, config or initial gait";
  const YAML::Node state = readPhaseCheckpoint(dir_, fingerprint(), kGraphCheckpointFormat, another);
  if (state.IsNull()) return false;
  if (!state["backend"] || state["backend"].as<std::string>() != "graph") {
    throw std::runtime_error("results folder '" + dir_ + "' holds a checkpoint of " + another +
                             ": give another results_dir or delete it");
  }
  const std::string state_path = path("checkpoint/state.yaml");
  completed_ = state["completed_phases"].as<int>();
  episodes_ = state["episodes"].as<long>();
  wall_before_ = state["wall_clock_s"].as<double>();
  compensator_trained_ = state["compensator_trained"].as<bool>();
  params_ = cpgParamsFromYaml(state["cpg_params"], state_path);
  initial_metrics_.present = static_cast<bool>(state["initial"]);
  if (initial_metrics_.present) initial_metrics_.metrics = metricsFromYaml(state["initial"]);
  after_es0_.present = static_cast<bool>(state["after_es0"]);
  if (after_es0_.present) after_es0_.metrics = metricsFromYaml(state["after_es0"]);
  if (compensator_trained_) backend_.loadLearner(path("checkpoint/" + state["learner"].as<std::string>()));
  rows_ = readCheckpointRows(dir_, episodes_);
  return true;
}

void GraphTrainer::writeResults() {
  backend_.setLearning(false);
  backend_.setCompensating(compensator_trained_);
  const EpisodeMetrics final_metrics = backend_.runEpisode(params_);
  std::ofstream(path("task.yaml")) << taskSpecToYaml(task_);
  std::ostringstream s;
  s << "{\n  \"task\": \"" << task_.name << "\",\n  \"backend\": \"graph\",\n  \"initial\": "
    << metricsJson(initial_metrics_.metrics)
    << ",\n  \"after_es\": " << (after_es0_.present ? metricsJson(after_es0_.metrics) : "null")
    << ",\n  \"final\": " << metricsJson(final_metrics) << ",\n  \"episodes\": " << episodes_
    << ",\n  \"planned_episodes\": " << plannedEpisodes(phases_) << ",\n  \"wall_clock_s\": " << wall_before_
    << ",\n  \"phases\": [";
  for (size_t i = 0; i < phases_.size(); ++i) s << (i ? ", " : "") << "\"" << phases_[i].name << "\"";
  s << "],\n  \"seed\": " << config_.seed << "\n}\n";
  writeFileAtomically(path("summary.json"), s.str());
}

}  // namespace asc_fish

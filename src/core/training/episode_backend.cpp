#include "asc_fish/core/training/episode_backend.h"

#include <stdexcept>

#include "asc_fish/core/learning/compensator_observation.h"

namespace asc_fish {

CompensatorConfig learnerConfig(const TrainConfig& config) {
  CompensatorConfig c = config.compensator;
  c.obs_dim = observationDim(c.observation);
  c.act_dim = kNumJoints;
  return c;
}

std::vector<EpisodeMetrics> EpisodeBackend::collectCompensatorEpisodes(const CpgParams&, long, int) {
  throw std::runtime_error(name() + " backend cannot collect compensator episodes in parallel (compensator_collectors)");
}

void SerialBackend::switchTo(bool compensating, bool learning) {
  // Learning off first: a learner never runs learning while its output is off.
  if (learning_ != learning && !learning) {
    setLearning(false);
    learning_ = false;
  }
  if (compensating_ != compensating) {
    setCompensating(compensating);
    compensating_ = compensating;
  }
  if (learning_ != learning) {
    setLearning(learning);
    learning_ = learning;
  }
}

void SerialBackend::forgetSwitches() {
  compensating_.reset();
  learning_.reset();
  world_key_.reset();
}

void SerialBackend::applyWorld(const EpisodeWorld*) {
  throw std::runtime_error(name() + " backend cannot run an episode in another world than its own");
}

void SerialBackend::switchWorld(std::unique_ptr<EpisodeWorld> world, long key) {
  if (!worlds_.randomised()) return;
  if (!world) key = -1;
  // A world is a function of its episode index: the same key, the same world.
  if (world_key_ == key) return;
  applyWorld(world.get());
  world_key_ = key;
}

std::vector<EpisodeMetrics> SerialBackend::evaluateCandidates(const std::vector<CpgParams>& candidates,
                                                              bool compensating, long first_episode,
                                                              const std::atomic<bool>* stop) {
  switchTo(compensating, false);
  switchWorld(worlds_.esGeneration(first_episode), first_episode);
  std::vector<EpisodeMetrics> out;
  for (const CpgParams& p : candidates) {
    if (stop && *stop) break;
    out.push_back(runEpisode(p));
  }
  return out;
}

EpisodeMetrics SerialBackend::runCompensatorEpisode(const CpgParams& params, bool learn, long episode) {
  switchTo(true, learn);
  switchWorld(worlds_.compensatorEpisode(episode), episode);
  return runEpisode(params);
}

EpisodeMetrics SerialBackend::evaluate(const CpgParams& params, bool compensating, std::vector<TrajectoryRow>* trajectory) {
  switchTo(compensating, false);
  switchWorld(nullptr, -1);
  if (trajectory) trajectory->clear();
  return runEpisode(params);
}

EpisodeMetrics SerialBackend::evaluateInVerificationWorld(const CpgParams& params, bool compensating, int k) {
  switchTo(compensating, false);
  // Keys below -1: no training episode's (>= 0) nor the nominal world's (-1).
  switchWorld(worlds_.verification(k), -2 - static_cast<long>(k));
  return runEpisode(params);
}

}  // namespace asc_fish

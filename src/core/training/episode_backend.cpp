#include "asc_fish/core/training/episode_backend.h"

namespace asc_fish {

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
}

std::vector<EpisodeMetrics> SerialBackend::evaluateCandidates(const std::vector<CpgParams>& candidates,
                                                              bool compensating, long, const std::atomic<bool>* stop) {
  switchTo(compensating, false);
  std::vector<EpisodeMetrics> out;
  for (const CpgParams& p : candidates) {
    if (stop && *stop) break;
    out.push_back(runEpisode(p));
  }
  return out;
}

EpisodeMetrics SerialBackend::runCompensatorEpisode(const CpgParams& params, bool learn, long) {
  switchTo(true, learn);
  return runEpisode(params);
}

EpisodeMetrics SerialBackend::evaluate(const CpgParams& params, bool compensating, std::vector<TrajectoryRow>* trajectory) {
  switchTo(compensating, false);
  if (trajectory) trajectory->clear();
  return runEpisode(params);
}

}  // namespace asc_fish

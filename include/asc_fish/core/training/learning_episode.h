#pragma once
// LearningEpisode: a compensator learning during one Rollout, transition by transition as the
// sac_compensator node learns in the graph. Every tick it explores on what it observes (the noisy
// state in a world with observation noise), stores the tick's transition with what the next tick
// will observe as its next observation (as the node: the noisy one, not the true state), and updates
// `updates_per_tick` times. Reaching the target or diverging ends the episode (a terminal
// transition); the time limit only truncates it. The observation is the compensator's config's
// (heading, course or steer) and the reward eq. 7 with its course term (courseShapedReward).
#include <Eigen/Core>

#include "asc_fish/core/episode/rollout.h"
#include "asc_fish/core/learning/compensator.h"
#include "asc_fish/core/learning/compensator_observation.h"

namespace asc_fish {

class LearningEpisode {
 public:
  LearningEpisode(Compensator& comp, const Rollout& rollout, int updates_per_tick)
      : comp_(comp), rollout_(rollout), updates_per_tick_(updates_per_tick) {}
  // Sets o's compensator and on_tick; this object must outlive the run.
  void attach(Rollout::Options* o);

 private:
  Compensator& comp_;
  const Rollout& rollout_;
  int updates_per_tick_;
  CompensatorObserver observe_;  // the policy's observation (its course filter restarts per run)
  Eigen::VectorXd obs_, act_;
  bool pending_ = false;
};

}  // namespace asc_fish

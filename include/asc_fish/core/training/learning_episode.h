#pragma once
// LearningEpisode: a compensator learning during one Rollout, transition by transition as the
// sac_compensator node learns in the graph. Every tick it explores on what it observes (the noisy
// state in a world with observation noise), stores the tick's transition with what the next tick
// will observe as its next observation (as the node: the noisy one, not the true state), and updates
// `updates_per_tick` times. Reaching the target or diverging ends the episode (a terminal
// transition); the time limit only truncates it. The observation is the compensator's config's
// (heading, course, steer or track) and the reward eq. 7 with its course term (courseShapedReward).
#include <Eigen/Core>
#include <vector>

#include "asc_fish/core/episode/rollout.h"
#include "asc_fish/core/learning/compensator.h"
#include "asc_fish/core/learning/compensator_observation.h"

namespace asc_fish {

// One episode's transitions as a collector gathered them (TrainConfig::compensator_collectors),
// for the learner to store later, and its ticks (the learner updates updates_per_tick per tick).
struct CollectedEpisode {
  struct Transition {
    Eigen::VectorXd obs, action, next_obs;
    double reward = 0.0;
    bool terminal = false;
  };
  std::vector<Transition> transitions;
  long ticks = 0;
};

// Stores the episodes' transitions in `learner` in their order, then updates it updates_per_tick per tick.
void learnFrom(Compensator& learner, const std::vector<CollectedEpisode>& episodes, int updates_per_tick);

class LearningEpisode {
 public:
  LearningEpisode(Compensator& comp, const Rollout& rollout, int updates_per_tick)
      : comp_(comp), rollout_(rollout), updates_per_tick_(updates_per_tick) {}
  // A collector: `comp` explores as above, but its transitions and ticks go to `record` (nothing
  // stored in `comp`, no update).
  LearningEpisode(Compensator& comp, const Rollout& rollout, CollectedEpisode* record)
      : comp_(comp), rollout_(rollout), updates_per_tick_(0), record_(record) {}
  // Sets o's compensator and on_tick; this object must outlive the run.
  void attach(Rollout::Options* o);

 private:
  Compensator& comp_;
  const Rollout& rollout_;
  int updates_per_tick_;
  CollectedEpisode* record_ = nullptr;
  CompensatorObserver observe_;  // the policy's observation (its course filter restarts per run)
  Eigen::VectorXd obs_, act_;
  bool pending_ = false;
};

}  // namespace asc_fish

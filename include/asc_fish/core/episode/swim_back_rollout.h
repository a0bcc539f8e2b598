#pragma once
// The swim back in process: the core SwimBack driving a FishSim through the same pieces the graph
// runs between two episodes (the Hopf CPG taking the swim back's parameters without a restart, the
// ServoMux with its e-stop for the glide, no compensation), from where an episode ended (Rollout's
// capture_end) to where the next one starts. So a training's episodes can be chained in one
// simulator (a tank with walls: FishSimOptions::walls) as they are on a real fish, and what
// imperfect starts do to the scores can be measured (swim_back_spread). With SwimBackTracking the
// controller sees what it sees on a real fish or in the rehearsal tank: the true head pose through
// the TrackerEmulator (its rate, noise, latency and dropouts) and the PoseTracker (tracker_odom's
// estimate, about 0.1 s old), and the fish held at the safe pose while the tracker has lost it.
#include <optional>
#include <string>
#include <vector>

#include "asc_fish/core/episode/rollout.h"
#include "asc_fish/core/episode/swim_back.h"
#include "asc_fish/core/tracking/pose_tracker.h"
#include "asc_fish/core/tracking/tracker_emulator.h"

namespace asc_fish {

struct SwimBackLeg {
  SwimBackMode outcome = SwimBackMode::kOperator;  // kReady, or kOperator (failed, or max_time)
  double time_s = 0.0;    // of the leg (fish time)
  double energy_j = 0.0;  // servo energy of the leg
  int attempts = 0;
  double held_s = 0.0;  // with tracking: how long the fish was held for want of a fresh estimate
  std::vector<std::string> notes;  // the controller's, in order
  // kReady: where the next episode goes on from (Rollout::Options::start): the fish at rest at
  // next.pose, the CPG running in the swim back's phase, the mux at the safe pose, e-stop released.
  RolloutStart next;
  std::vector<TrajectoryRow> trajectory;  // with record_trajectory
};

struct SwimBackTracking {
  TrackerEmulatorOptions emulator;  // the rehearsal tank's defaults (tank.launch); seed it per leg
  PoseTrackerOptions tracker;       // tracker_odom's defaults
  // s: an estimate older than this holds the fish (the trainer's tracker_timeout, 0.25 with a pose
  // tracker, plus its 0.5 s of grace), and so does a track the PoseTracker has dropped (no pose for
  // its timeout, 0.5 s), a little sooner than the trainer, which sees only that odometry stopped.
  double hold_after = 0.75;
};

// Runs `controller` (begun afresh) from `from` in `sim` (restored to from.sim; its model and walls
// are the tank's) until it is ready or asks for the operator, at most max_time_s. Throws
// std::invalid_argument for an incomplete `from` (and, from the tracker's options, for one out of
// range). Without `tracking` the controller sees the true state at every control tick.
SwimBackLeg runSwimBack(FishSim& sim, const RolloutStart& from, SwimBack& controller,
                        double max_time_s, bool record_trajectory = false,
                        const std::optional<SwimBackTracking>& tracking = std::nullopt);

}  // namespace asc_fish

#pragma once
// GraphEpisodeFeed: what happens between the fish's messages and a GraphEpisode when an episode runs
// through the graph (the trainer node's backend graph and its demonstrations), ROS-free so that it is
// tested without a graph. The node only turns each message into its part of a FishState and calls
// the add* functions from its callbacks; its worker thread runs the episode here.
//
// - Ticks. In simulation a tick is the odometry, joint states (and measured energy) of one stamp,
//   paired by StampPairer. On a real fish a tick is a joint-state message (the driver's) with the
//   newest odometry (the tracker's, which does not share the driver's stamps), if it is at most
//   tracker_timeout from it; otherwise the tick is skipped.
// - Time. A state's time is its stamp less the start's, in seconds as ROS computes a Duration's.
//   In simulation the start is the reset's stamp (earlier states are dropped); on a real fish the
//   first tick after the operator is ready.
// - Metered energy (Config::metered). Each tick's energy is the servo rail's energy over the tick,
//   [previous tick's stamp, this tick's], from a power meter's stamped samples (PowerMeter). A tick
//   waits for the meter to reach its stamp (or for ticks power_timeout later: a meter that lags or
//   stopped). A tick whose energy is not known (no sample, stale, a gap, a refused sample) ends the
//   episode unscored: run() throws EpisodeNotScored, naming why; it is never read as zero.
// - The operator (real fish). Before each episode the fish is held (Hooks::askOperator) until the
//   operator says it is at the start (operatorReady: ~next_episode). An episode whose first tick
//   is more than start_tolerance from the task's start is not scored: the operator is asked again.
#include <Eigen/Core>

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>

#include "asc_fish/core/episode/graph_episode.h"
#include "asc_fish/core/episode/power_meter.h"
#include "asc_fish/core/episode/stamp_pairer.h"
#include "asc_fish/core/sim/fish_types.h"

namespace asc_fish {

// later - earlier (ns) in seconds, as ros::Duration::toSec gives it (whole seconds + 1e-9 * the rest).
double secondsBetween(std::int64_t later_ns, std::int64_t earlier_ns);

// An episode that cannot be scored (the metered energy of a tick is not known): the caller runs it
// again, or gives up naming what() after some.
class EpisodeNotScored : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Empty when an episode's energy is plausible; otherwise why a training must not go on with it: an
// episode of `ticks` ticks whose energy is exactly 0 J (efforts through a driver that reports none,
// a meter that reads 0 A) would train speed alone. `source`: the ~energy_source value, named.
std::string zeroEnergyProblem(double energy_j, int ticks, const std::string& source);

// On a real fish, the first tick found the fish farther from the task's start than start_tolerance
// (Hooks::refused named it): nothing is scored, and the caller starts the episode over (swims the
// fish back or asks the operator again, then restarts the CPG), as for any episode.
class StartRefused : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// In simulation, the first whole tick after the reset was not the reset's own: its state was lost
// (a subscription that connected after the simulator had published it). The episode would begin
// ticks late and score another trajectory than the in-process one: the caller resets again.
struct MissedEpisodeStart : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class GraphEpisodeFeed {
 public:
  struct Config {
    bool real_fish = false;
    bool measured_energy = true;   // simulation: a tick also waits for its energy
    double start_tolerance = 0.3;  // m (real fish)
    double tracker_timeout = 0.1;  // s (real fish)
    bool metered = false;          // the energy from addPower's samples (then not measured_energy)
    double power_timeout = 0.1;    // s: PowerMeter's timeout, and how long a tick waits for the meter
    // Ticks that may wait for a message of a topic that has not sent a later stamp yet. Only a topic
    // that stopped fills it: a connection that lags (a loaded machine) must not lose ticks.
    std::size_t pair_window = 3000;
  };
  // What the node does for the feed. Each is called with the feed's lock held: none may call the feed.
  struct Hooks {
    std::function<void(const std::string&)> skipped;     // a tick skipped (many may come: throttle)
    std::function<void(const std::string&)> refused;     // a real fish's start not scored
    std::function<void()> askOperator;                   // hold the fish, ask for ~next_episode
    std::function<void()> operatorCame;                  // the fish is at the start: the episode starts
    std::function<void(const Eigen::Vector2d&)> newTarget;  // the task moved on to its next target
    std::function<bool()> ok;                            // false: the process is shutting down (none: true)
  };

  // `stop` (the trainer's stop flag) ends a wait for the operator; ok() false ends any wait.
  GraphEpisodeFeed(const Config& config, Hooks hooks, const std::atomic<bool>& stop);

  // The graph's side (its callback threads). odom holds a state's pose and velocities (readOdometry),
  // joints its q, dq and tau (readJointState); the rest of each is ignored. Stamps in ns.
  void addOdom(std::int64_t stamp, const FishState& odom);
  void addJoints(std::int64_t stamp, const FishState& joints);
  void addEnergy(std::int64_t stamp, double energy);
  // A power meter's sample (metered): empty when kept, otherwise why it is refused.
  std::string addPower(std::int64_t stamp, double voltage, double current);
  // ~next_episode: true when an episode was waiting for the operator (it then starts).
  bool operatorReady();
  // ~start while training: on a real fish during an episode the operator is ready; false otherwise.
  bool startWhileRunning();
  // Wakes every wait to look at stop and ok() again.
  void wake();

  // The worker's side, one episode: begin(); then on a real fish waitForOperator(); then run().
  void begin();
  // Throws when stopped before the operator came.
  void waitForOperator();
  // Feeds the ticks to `episode` until it is done, or ok() is false. start_ns: the reset's stamp
  // (simulation; ignored on a real fish). Throws when no tick comes for timeout_s (wall), and
  // MissedEpisodeStart when the first tick from start_ns on is not start_ns's (simulation), and
  // StartRefused when the real fish is not at the start.
  void run(GraphEpisode* episode, const TaskSpec& task, std::int64_t start_ns, double timeout_s);

  // Real fish: the newest tracked odometry (stamp ns, state), for what drives the fish between
  // episodes (the swim back); none before the first.
  std::optional<std::pair<std::int64_t, FishState>> newestTracked();
  // Between episodes: the servo rail's energy integrated from the meter's samples (trapezoid by
  // stamp) while on; meterLeg(true) starts it at 0.
  void meterLeg(bool on);
  double legEnergy();
  // Real fish: the fish was brought to the start by other means than the operator (the swim back):
  // the states of until now are dropped and the episode starts (Hooks::operatorCame), as when the
  // operator is ready.
  void startNow();
  // Real fish: the episode starts at the next state, not at those in since the start was called
  // (the CPG restarted in between: the states before it are of the old oscillator state).
  void dropTicksSoFar();

  bool collecting() const { return collecting_; }
  long skippedTicks() const { return skipped_ticks_; }    // in the current episode
  long refusedStarts() const { return refused_starts_; }  // in all episodes
  bool waitingForOperator() const { return waiting_for_operator_; }

 private:
  struct Tick {
    std::int64_t stamp;
    FishState state;
  };
  using Pairer = StampPairer<FishState, FishState>;

  void handOnPairs();      // caller holds mutex_
  void push(std::int64_t stamp, const FishState& odom, const FishState& joints, double energy);  // ditto
  void releaseMetered();   // ditto: the ticks the meter has reached (or never will)
  // The worker: the metered energy of the tick at `stamp` since the last one; throws EpisodeNotScored.
  double meteredEnergy(std::int64_t last_stamp, std::int64_t stamp);
  void skip(const std::string& why);                                                      // ditto
  void dropTicks();  // ditto: the states so far, and their skipped count
  bool ok() const { return !hooks_.ok || hooks_.ok(); }

  const Config config_;
  const Hooks hooks_;
  const std::atomic<bool>& stop_;

  std::mutex mutex_;  // guards all below; the atomics are also read without it
  std::condition_variable cv_;
  std::atomic<bool> collecting_{false};
  bool operator_ready_ = false;
  std::atomic<bool> waiting_for_operator_{false};
  std::deque<Tick> ticks_;
  std::deque<Tick> unmetered_;  // metered: ticks waiting for the meter to reach their stamp
  std::int64_t newest_tick_ = 0;
  Pairer pairer_;
  PowerMeter meter_;  // metered: the rail's samples
  std::optional<std::pair<std::int64_t, FishState>> tracker_;  // real fish: the newest odometry
  std::atomic<long> skipped_ticks_{0};
  std::atomic<long> refused_starts_{0};
  bool leg_metering_ = false;
  double leg_energy_ = 0.0, leg_last_power_ = 0.0;
  std::int64_t leg_last_stamp_ = 0;
};

}  // namespace asc_fish

#include "asc_fish/core/episode/graph_episode_feed.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>

#include "asc_fish/core/util/format.h"
#include "asc_fish/core/util/stopped.h"

namespace asc_fish {
namespace {

constexpr std::int64_t kNsPerS = 1000000000;

}  // namespace

double secondsBetween(std::int64_t later_ns, std::int64_t earlier_ns) {
  const std::int64_t d = later_ns - earlier_ns;
  std::int64_t sec = d / kNsPerS, nsec = d % kNsPerS;
  if (nsec < 0) {  // ROS keeps the nanoseconds in [0, 1 s)
    nsec += kNsPerS;
    --sec;
  }
  return static_cast<double>(sec) + 1e-9 * static_cast<double>(nsec);
}

std::string zeroEnergyProblem(double energy_j, int ticks, const std::string& source) {
  if (ticks < 2 || energy_j != 0.0) return "";
  std::string why = format("the episode's servo energy is exactly 0 J over %d ticks with energy_source ", ticks) + source;
  if (source == "efforts") {
    why += ": the driver reports no joint efforts (the Maestro reports none). Meter the servo rail on "
           "fish/power_meter and set energy_source:=power (docs/power_meter.md)";
  } else if (source == "power") {
    why += ": the power meter reads 0 W: is fish/power_meter the servo rail's meter, and the rail on?";
  } else {
    why += ": fish/energy reads 0 J";
  }
  return why + "; the reward's energy term would be gone and the training would learn speed alone";
}

GraphEpisodeFeed::GraphEpisodeFeed(const Config& config, Hooks hooks, const std::atomic<bool>& stop)
    : config_(config),
      hooks_(std::move(hooks)),
      stop_(stop),
      pairer_(config.measured_energy && !config.metered, config.pair_window),
      meter_(config.power_timeout) {}

void GraphEpisodeFeed::addOdom(std::int64_t stamp, const FishState& odom) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (config_.real_fish) {
    tracker_.emplace(stamp, odom);
    return;
  }
  pairer_.addOdom(stamp, odom);
  handOnPairs();
}

void GraphEpisodeFeed::addJoints(std::int64_t stamp, const FishState& joints) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!config_.real_fish) {
    pairer_.addJoints(stamp, joints);
    handOnPairs();
    return;
  }
  if (tracker_ && std::abs(secondsBetween(stamp, tracker_->first)) <= config_.tracker_timeout) {
    push(stamp, tracker_->second, joints, 0.0);
  } else {
    skip(format("no fish/odom within %.2f s of the joint states at %.3f s: tick skipped", config_.tracker_timeout,
                secondsBetween(stamp, 0)));
  }
}

void GraphEpisodeFeed::addEnergy(std::int64_t stamp, double energy) {
  std::lock_guard<std::mutex> lock(mutex_);
  pairer_.addEnergy(stamp, energy);
  handOnPairs();
}

std::string GraphEpisodeFeed::addPower(std::int64_t stamp, double voltage, double current) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::string why = meter_.add(stamp, voltage, current);
  if (leg_metering_ && why.empty()) {
    const double power = voltage * current;
    if (leg_last_stamp_ != 0 && stamp > leg_last_stamp_) {
      leg_energy_ += 0.5 * (leg_last_power_ + power) * secondsBetween(stamp, leg_last_stamp_);
    }
    if (stamp > leg_last_stamp_) {
      leg_last_stamp_ = stamp;
      leg_last_power_ = power;
    }
  }
  // Between episodes only the samples the next episode's first tick may need are kept.
  if (!collecting_) meter_.forgetBefore(meter_.newest() - static_cast<std::int64_t>(config_.power_timeout * 1e9));
  releaseMetered();
  return why;
}

void GraphEpisodeFeed::releaseMetered() {
  const auto wait = static_cast<std::int64_t>(config_.power_timeout * 1e9);
  bool released = false;
  while (!unmetered_.empty() &&
         (meter_.newest() >= unmetered_.front().stamp || newest_tick_ - unmetered_.front().stamp >= wait)) {
    ticks_.push_back(std::move(unmetered_.front()));
    unmetered_.pop_front();
    released = true;
  }
  if (released) cv_.notify_all();
}

double GraphEpisodeFeed::meteredEnergy(std::int64_t last_stamp, std::int64_t stamp) {
  const PowerMeter::Energy e = meter_.energy(last_stamp, stamp);
  if (!e.known) {
    collecting_ = false;
    ticks_.clear();
    unmetered_.clear();
    throw EpisodeNotScored(format("episode not scored: the servo rail's energy over the tick [%.3f, %.3f] s is not "
                                  "known: fish/power_meter: ",
                                  stamp * 1e-9 - secondsBetween(stamp, last_stamp), stamp * 1e-9) +
                           e.why);
  }
  meter_.forgetBefore(last_stamp);
  return e.joules;
}

void GraphEpisodeFeed::handOnPairs() {
  std::vector<Pairer::Tick> ready;
  std::vector<Pairer::Skipped> skipped;
  pairer_.take(&ready, &skipped);
  for (const Pairer::Skipped& k : skipped) {
    skip(format("the tick at %.3f s came without ", k.stamp * 1e-9) + (k.odom ? "" : "fish/odom ") +
         (k.joints ? "" : "fish/joint_states ") +
         (k.energy || !config_.measured_energy ? "" : "fish/energy (no simulator? set energy_source:=efforts)") +
         ": skipped");
  }
  for (const Pairer::Tick& t : ready) push(t.stamp, t.odom, t.joints, t.energy);
}

void GraphEpisodeFeed::push(std::int64_t stamp, const FishState& odom, const FishState& joints, double energy) {
  if (!collecting_) return;
  FishState s = odom;
  s.q = joints.q;
  s.dq = joints.dq;
  s.tau = joints.tau;
  s.energy = energy;
  // Non-finite values pass on: the core Task ends the episode as diverged on them.
  if (config_.metered) {
    newest_tick_ = std::max(newest_tick_, stamp);
    unmetered_.push_back(Tick{stamp, s});
    releaseMetered();
    return;
  }
  ticks_.push_back(Tick{stamp, s});
  cv_.notify_all();
}

void GraphEpisodeFeed::skip(const std::string& why) {
  if (!collecting_) return;
  ++skipped_ticks_;
  if (hooks_.skipped) hooks_.skipped(why);
}

bool GraphEpisodeFeed::operatorReady() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!waiting_for_operator_ || operator_ready_) return false;
  operator_ready_ = true;
  cv_.notify_all();
  return true;
}

bool GraphEpisodeFeed::startWhileRunning() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!config_.real_fish || !collecting_) return false;
  operator_ready_ = true;
  cv_.notify_all();
  return true;
}

std::optional<std::pair<std::int64_t, FishState>> GraphEpisodeFeed::newestTracked() {
  std::lock_guard<std::mutex> lock(mutex_);
  return tracker_;
}

void GraphEpisodeFeed::meterLeg(bool on) {
  std::lock_guard<std::mutex> lock(mutex_);
  leg_metering_ = on;
  if (on) {
    leg_energy_ = 0.0;
    leg_last_stamp_ = 0;
  }
}

double GraphEpisodeFeed::legEnergy() {
  std::lock_guard<std::mutex> lock(mutex_);
  return leg_energy_;
}

void GraphEpisodeFeed::dropTicks() {
  ticks_.clear();
  unmetered_.clear();
  skipped_ticks_ = 0;  // a hold's or a return's are not the episode's
}

void GraphEpisodeFeed::startNow() {
  std::lock_guard<std::mutex> lock(mutex_);
  dropTicks();
  if (hooks_.operatorCame) hooks_.operatorCame();
}

void GraphEpisodeFeed::dropTicksSoFar() {
  std::lock_guard<std::mutex> lock(mutex_);
  dropTicks();
}

void GraphEpisodeFeed::wake() {
  std::lock_guard<std::mutex> lock(mutex_);
  cv_.notify_all();
}

void GraphEpisodeFeed::begin() {
  std::lock_guard<std::mutex> lock(mutex_);
  dropTicks();
  pairer_.clear();
  collecting_ = true;
  operator_ready_ = false;
}

void GraphEpisodeFeed::waitForOperator() {
  std::unique_lock<std::mutex> lock(mutex_);
  operator_ready_ = false;
  waiting_for_operator_ = true;
  if (hooks_.askOperator) hooks_.askOperator();
  cv_.wait(lock, [&] { return operator_ready_ || stop_ || !ok(); });
  waiting_for_operator_ = false;
  if (!operator_ready_) {
    collecting_ = false;
    throw Stopped("stopped while waiting for the operator");
  }
  dropTicks();  // the states of while the fish was held and placed
  if (hooks_.operatorCame) hooks_.operatorCame();
}

void GraphEpisodeFeed::run(GraphEpisode* episode, const TaskSpec& task, std::int64_t start_ns, double timeout_s) {
  const auto timeout = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(timeout_s));
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::int64_t last_stamp = 0;  // metered: the previous tick's
  double metered_j = 0.0;       // metered: since the episode's first tick
  std::unique_lock<std::mutex> lock(mutex_);
  while (!episode->done()) {
    if (!cv_.wait_until(lock, deadline, [&] { return !ticks_.empty() || !ok(); })) {
      collecting_ = false;
      throw std::runtime_error("episode timed out after " + std::to_string(timeout_s) + " s (wall) at t = " +
                               std::to_string(episode->ticks() * 0.02) + " s: is the fish reporting?");
    }
    if (!ok()) break;
    Tick t = std::move(ticks_.front());
    ticks_.pop_front();
    if (!episode->started()) {
      if (config_.real_fish) {
        const double off = std::hypot(t.state.pose.x - task.start.x, t.state.pose.y - task.start.y);
        if (off > config_.start_tolerance) {
          ++refused_starts_;
          const std::string why = format("episode not scored: the fish starts at (%.2f, %.2f), %.2f m from the task's "
                                         "start (start_tolerance %.2f m)",
                                         t.state.pose.x, t.state.pose.y, off, config_.start_tolerance);
          if (hooks_.refused) hooks_.refused(why);
          collecting_ = false;
          ticks_.clear();
          unmetered_.clear();
          throw StartRefused(why);
        }
        start_ns = t.stamp;
      }
      if (t.stamp < start_ns) continue;  // a state from before the reset
      if (!config_.real_fish && t.stamp != start_ns) {
        collecting_ = false;
        ticks_.clear();
        throw MissedEpisodeStart(format("the episode's first state (%.3f s) never came whole; the first was at %.3f s",
                                        start_ns * 1e-9, t.stamp * 1e-9));
      }
      t.state.time = secondsBetween(t.stamp, start_ns);
      if (config_.metered) {
        last_stamp = t.stamp;
        metered_j = 0.0;
        t.state.energy = 0.0;
      }
      episode->begin(t.state);
      continue;
    }
    t.state.time = secondsBetween(t.stamp, start_ns);
    if (config_.metered) {
      if (t.stamp <= last_stamp) continue;  // a repeated stamp: GraphEpisode would ignore it too
      metered_j += meteredEnergy(last_stamp, t.stamp);
      last_stamp = t.stamp;
      t.state.energy = metered_j;
    }
    const int target_before = episode->task().currentIndex();
    if (episode->add(t.state) && episode->task().currentIndex() != target_before && hooks_.newTarget) {
      hooks_.newTarget(episode->currentTarget());
    }
  }
  collecting_ = false;
  ticks_.clear();
}

}  // namespace asc_fish

#pragma once
// Compensator: the local module of Adversarial Structured Control, a learned policy whose output is
// bounded by actionScale() (K_l) per joint and added to the CPG's command. Sac and Ddpg implement
// it; the trainer and the sac_compensator node pick one by name through makeCompensator(), so the
// same object is trained in-process and runs in the node.
//
// Actions cross this interface in applied units (within +-actionScale()). Inside, the learners
// work with the normalised action a / K_l in [-1, 1]: the critics see that, so their input is
// equally well conditioned whatever K_l is.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "asc_fish/core/util/binary_io.h"

namespace asc_fish {

// A CompensatorConfig field that validate() refuses: what() names field, value and rule; field()
// lets a reader that knows the field by another name (the sac_compensator node's ~k_l) name it so.
class ConfigFieldError : public std::invalid_argument {
 public:
  ConfigFieldError(const std::string& field, const std::string& message)
      : std::invalid_argument(message), field_(field) {}
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

struct CompensatorConfig {
  std::string algorithm = "sac";   // "sac" or "ddpg"
  int obs_dim = 1;
  int act_dim = 1;
  std::vector<int> hidden_sizes{32, 32};  // the paper's 2 x 32, for actor and critics
  std::string activation = "tanh";  // of the hidden layers: "tanh" or "relu" (RLtools' benchmark)
  // What the fish's compensator sees: "heading" (the paper's), "course", "steer" or "track" (compensator_observation.h).
  // It sets obs_dim where the fish's observation is built; the learners themselves read only obs_dim.
  std::string observation = "heading";
  // The fish's learning reward: eq. 7 minus course_weight * |course error| (rad), course observation
  // only (courseShapedReward, compensator_observation.h). 0: the paper's reward.
  double course_weight = 0.0;
  double action_scale = 0.02;      // K_l: every action entry lies within +-action_scale
  double lr = 3e-4;                // Adam, actor and critics (and SAC's temperature)
  int batch_size = 256;
  double gamma = 0.99;
  double tau = 0.005;              // Polyak rate of the target critics (and DDPG's target actor)
  long buffer_capacity = 200000;  // 1.1 h of 50 Hz ticks; 34 MB for the fish in float
  long update_after = 1000;        // no gradient step before the buffer holds this many
  long random_steps = 0;           // the first stochastic actions are uniform (exploration warm-up)
  // SAC
  double initial_alpha = 1.0;
  bool auto_alpha = true;
  double target_entropy = 0.0;     // of the tanh-space policy; 0 means -act_dim (see sac.h)
  // The actor's initial log sigma (tanh space), the same for every observation; unset: what the
  // network's initialisation gives (about 0, a spread over the whole +-K_l). Why: at K_l = 0.1 an
  // exploring action that spans +-K_l every 20 ms dithers the servos at 50 Hz, and the learning
  // episodes cost 40-80 times the gait's energy (docs/robustness.md, task 2).
  std::optional<double> initial_log_std;
  // The exploring noise's correlation from one action to the next (an AR(1) coefficient rho per
  // 20 ms tick: rho * the last noise + sqrt(1 - rho^2) * a fresh draw, the same spread). 0: a fresh
  // draw every tick (the standard SAC and DDPG). Why: noise drawn anew at 50 Hz dithers the servos,
  // and at K_l = 0.1 task 2's learning episodes cost some ten times an ES episode's energy (servo
  // chatter on a real fish); correlated noise explores as far at a fraction of it (docs/sac.md).
  double exploration_correlation = 0.0;
  // The fish's left-right mirror as the signs of the observation's entries under it (empty: off;
  // mirrorSigns() in compensator_observation.h gives them for the fish's observations). Set, the SAC
  // actor is odd under it: mean(diag(mirror) o) = -mean(o), the same spread; so the policy's mean is
  // 0 where the observation is its own mirror (on course), and the compensator cannot act as a
  // constant offset that the ES rounds then tune the CPG around (docs/robustness.md). SAC only.
  std::vector<double> mirror;
  // A fixed linear term added to the SAC actor's mean before the squash, one weight per observation
  // entry and the same for every joint (empty: off): mean(o) = net(o) + prior . o. coursePrior() in
  // compensator_observation.h makes it the hand course law u = -G * course error (small errors;
  // K_l * tanh(...) saturates it at K_l), so the learner starts from feedback that steers and
  // learns a residual on top (residual policy learning, Silver et al. 2018). Not learnt, no
  // gradient: the losses and their gradients are those of the shifted mean. With a mirror, it must
  // be odd too (no weight on an entry the mirror keeps). SAC only.
  std::vector<double> prior;
  // With a prior, the actor loss gains prior_weight * mean ||net(o)||^2 (the mean's distance from the
  // prior, before the squash): a pull towards the prior that the critics must outweigh. Why:
  // eq. 7 pays a steering action's power at once and its course only through cos(heading error),
  // flat on course, so unregularised the SAC learns to cancel the law (docs/robustness.md). 0: off.
  double prior_weight = 0.0;
  // DDPG
  double exploration_noise = 0.1;  // Gaussian std, in units of action_scale
  std::uint64_t seed = 1;

  // Throws std::invalid_argument naming the first bad field and its value.
  void validate() const;
};

// One transition of a learner's replay buffer, the action in applied units (within +-K_l).
struct StoredTransition {
  Eigen::VectorXd obs, action, next_obs;
  double reward = 0.0;
  bool done = false;
};

// What one update() did.
struct UpdateStats {
  bool updated = false;  // false while the buffer holds fewer than max(update_after, batch_size)
  double critic_loss = 0.0;
  double actor_loss = 0.0;
  double alpha = 0.0;    // SAC's temperature after the step (0 for DDPG)
  double entropy = 0.0;  // SAC: minus the mean tanh-space log-probability of the batch
};

class Compensator {
 public:
  virtual ~Compensator() = default;

  virtual std::string algorithm() const = 0;
  virtual const CompensatorConfig& config() const = 0;
  int obsDim() const { return config().obs_dim; }
  int actDim() const { return config().act_dim; }
  double actionScale() const { return config().action_scale; }

  // The action for obs, each entry within +-actionScale(). deterministic: the policy's mean (what
  // is deployed); otherwise an exploring sample. Throws std::invalid_argument on a wrong size or
  // non-finite obs.
  virtual Eigen::VectorXd act(const Eigen::VectorXd& obs, bool deterministic) = 0;
  // Stores a transition; action as returned by act(). Throws std::invalid_argument on wrong sizes,
  // non-finite values or an action outside +-actionScale().
  virtual void observe(const Eigen::VectorXd& obs, const Eigen::VectorXd& action, double reward,
                       const Eigen::VectorXd& next_obs, bool done) = 0;
  // One gradient step on a sampled batch (if the buffer is full enough).
  virtual UpdateStats update() = 0;
  virtual long bufferSize() const = 0;
  // The replay buffer's transitions, oldest first (what it learns from; a test compares them).
  virtual std::vector<StoredTransition> storedTransitions() const = 0;
  virtual long updates() const = 0;

  // Versioned policy file (see writePolicyFile). load() refuses, with std::runtime_error, a file
  // of another format version, algorithm, sizes or action scale, a truncated or corrupted file;
  // the compensator is unchanged when it refuses.
  virtual void save(const std::string& path) const = 0;
  virtual void load(const std::string& path) = 0;
  // The whole learner, for a checkpoint: the networks, the optimisers' moments, the temperature,
  // the replay buffer, the random stream and the counters, so a learner loaded from it goes on
  // exactly as the one saved would have. Written atomically; loadLearner() refuses, as load() does,
  // a file of another version, algorithm or sizes, a truncated or corrupted one, unchanged.
  virtual void saveLearner(const std::string& path) const = 0;
  virtual void loadLearner(const std::string& path) = 0;
};

// action / scale, what the learners store; throws std::invalid_argument (naming `who`) for an
// action outside +-scale (sizes are checked by the replay buffer).
Eigen::VectorXd normalisedAction(const Eigen::VectorXd& action, double scale, const char* who);

// config, validated, for the learner `who` of `algorithm`; throws std::invalid_argument otherwise.
CompensatorConfig checkedCompensatorConfig(const CompensatorConfig& config, const std::string& algorithm,
                                           const char* who);

// Builds the compensator config.algorithm names; throws std::invalid_argument for a bad config.
std::unique_ptr<Compensator> makeCompensator(const CompensatorConfig& config);

// ---------------------------------------------------------------- policy file
// Little-endian binary: "ASCFPOL\0", uint32 version, uint32 length + algorithm name, uint32
// obs_dim, act_dim, number of hidden layers, each hidden size, (version >= 2: uint32 length + the
// activation's name), (>= 3: uint64 count + float64 mirror signs), (>= 4: uint64 count + float64
// prior weights), float64 action_scale, uint64 count of float64 values, the values, uint64 FNV-1a
// style hash of everything before it (binary_io.cpp's fnv1a; docs/sac.md).
constexpr std::uint32_t kPolicyFileVersion = 4;  // 2 adds the activation (1: tanh), 3 the mirror, 4 the prior

struct PolicyFileContents {
  std::string algorithm;
  int obs_dim = 0;
  int act_dim = 0;
  std::vector<int> hidden_sizes;
  std::string activation = "tanh";  // version 1 files are tanh; version 2 names it
  double action_scale = 0.0;
  std::vector<double> mirror;  // CompensatorConfig::mirror; version 3 files hold it, earlier ones have none
  std::vector<double> prior;   // CompensatorConfig::prior; version 4 files hold it, earlier ones have none
  std::vector<double> values;  // the networks' parameters, in the algorithm's own order
};

// The file's bytes, and the bytes parsed back (errors name `path`).
std::string policyFileBytes(const PolicyFileContents& contents);
PolicyFileContents parsePolicyFile(const std::string& bytes, const std::string& path);
// Throws std::runtime_error naming the path when it cannot be written.
void writePolicyFile(const std::string& path, const PolicyFileContents& contents);
// Throws std::runtime_error naming the path and what is wrong.
PolicyFileContents readPolicyFile(const std::string& path);
// Throws std::runtime_error when the file's algorithm, sizes or action scale differ from config.
void checkPolicyMatches(const PolicyFileContents& contents, const CompensatorConfig& config,
                        std::size_t expected_values, const std::string& path);
// The contents for a policy of `algorithm` with config's sizes and scale.
PolicyFileContents policyContents(const std::string& algorithm, const CompensatorConfig& config,
                                  std::vector<double> values);
// What Sac and Ddpg share: writes a policy file of `algorithm` with config's sizes and scale, and
// reads one back checked against config (readPolicyFile + checkPolicyMatches + finite values).
void savePolicyValues(const std::string& path, const std::string& algorithm, const CompensatorConfig& config,
                      std::vector<double> values);
std::vector<double> loadPolicyValues(const std::string& path, const CompensatorConfig& config,
                                     std::size_t expected_values);

// ---------------------------------------------------------------- learner checkpoint
// "ASCFLRN\0", uint32 version, the policy file's bytes (uint64 length + bytes), (version >= 2: the
// whole CompensatorConfig, learner_config.h), then the algorithm's learning state in its own order
// (learner_file.h; version >= 3 ends it with the exploring noise's state), uint64 FNV-1a hash of
// everything before it.
constexpr std::uint32_t kLearnerFileVersion = 3;  // 2 adds the config, 3 the exploring noise (correlation, state)

// What Sac and Ddpg share: a writer holding the header and the policy, to which the algorithm
// appends its learning state; and a reader past the policy (checked against config, values and the
// file's version out).
BinaryWriter beginLearnerFile(const std::string& algorithm, const CompensatorConfig& config,
                              std::vector<double> values);
void writeLearnerFile(const std::string& path, const BinaryWriter& w);
BinaryReader openLearnerFile(const std::string& path, const CompensatorConfig& config, std::size_t expected_values,
                             std::vector<double>& values, std::uint32_t* version);

}  // namespace asc_fish

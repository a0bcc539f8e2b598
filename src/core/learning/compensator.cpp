#include "asc_fish/core/learning/compensator.h"

#include <cmath>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "asc_fish/core/util/atomic_file.h"
#include "asc_fish/core/util/binary_io.h"
#include "asc_fish/core/util/to_text.h"
#include "asc_fish/core/learning/ddpg.h"
#include "asc_fish/core/learning/learner_config.h"
#include "asc_fish/core/learning/sac.h"

namespace asc_fish {

namespace {

void require(bool ok, const std::string& field, const std::string& value, const std::string& rule) {
  if (!ok) {
    throw ConfigFieldError(field, "compensator config: " + field + " = " + value + " is invalid (" + rule + ")");
  }
}

constexpr char kMagic[8] = {'A', 'S', 'C', 'F', 'P', 'O', 'L', '\0'};
constexpr char kLearnerMagic[8] = {'A', 'S', 'C', 'F', 'L', 'R', 'N', '\0'};

}  // namespace

void CompensatorConfig::validate() const {
  require(algorithm == "sac" || algorithm == "ddpg", "algorithm", "'" + algorithm + "'",
          "one of sac, ddpg");
  require(obs_dim >= 1, "obs_dim", toText(obs_dim), ">= 1");
  require(act_dim >= 1, "act_dim", toText(act_dim), ">= 1");
  require(!hidden_sizes.empty() && hidden_sizes.size() <= 8, "hidden_sizes",
          toText(hidden_sizes.size()) + " layers", "1 to 8 layers");
  for (int h : hidden_sizes) require(h >= 1 && h <= 1024, "hidden_sizes", toText(h), "1 to 1024 units");
  require(activation == "tanh" || activation == "relu", "activation", activation, "tanh or relu");
  require(observation == "heading" || observation == "course" || observation == "steer" || observation == "track",
          "observation", "'" + observation + "'", "heading, course, steer or track");
  require(std::isfinite(course_weight) && course_weight >= 0.0, "course_weight", toText(course_weight), "finite and >= 0");
  require(course_weight == 0.0 || observation != "heading", "course_weight", toText(course_weight),
          "0 unless observation is course, steer or track");
  require(std::isfinite(action_scale) && action_scale > 0.0, "action_scale", toText(action_scale),
          "finite and > 0");
  require(std::isfinite(lr) && lr > 0.0 && lr < 1.0, "lr", toText(lr), "in (0, 1)");
  require(batch_size >= 1 && batch_size <= 65536, "batch_size", toText(batch_size), "1 to 65536");
  require(gamma >= 0.0 && gamma < 1.0, "gamma", toText(gamma), "in [0, 1)");
  require(tau > 0.0 && tau <= 1.0, "tau", toText(tau), "in (0, 1]");
  require(buffer_capacity >= 1, "buffer_capacity", toText(buffer_capacity), ">= 1");
  require(update_after >= 0, "update_after", toText(update_after), ">= 0");
  require(random_steps >= 0, "random_steps", toText(random_steps), ">= 0");
  require(std::isfinite(initial_alpha) && initial_alpha > 0.0, "initial_alpha",
          toText(initial_alpha), "finite and > 0");
  require(std::isfinite(target_entropy), "target_entropy", toText(target_entropy), "finite");
  if (initial_log_std) {
    require(std::isfinite(*initial_log_std) && *initial_log_std >= Sac::kLogStdMin &&
                *initial_log_std <= Sac::kLogStdMax,
            "initial_log_std", toText(*initial_log_std), "in [-5, 2], the range log sigma is clamped to");
    require(algorithm == "sac", "initial_log_std", toText(*initial_log_std), "unset unless algorithm is sac");
  }
  require(std::isfinite(exploration_correlation) && exploration_correlation >= 0.0 && exploration_correlation < 1.0,
          "exploration_correlation", toText(exploration_correlation), "in [0, 1)");
  if (!mirror.empty()) {
    require(static_cast<int>(mirror.size()) == obs_dim, "mirror", toText(mirror.size()) + " signs",
            "one sign per observation entry (obs_dim " + toText(obs_dim) + ")");
    for (double m : mirror) require(m == 1.0 || m == -1.0, "mirror", toText(m), "+1 or -1");
    require(algorithm == "sac", "mirror", toText(mirror.size()) + " signs", "unset unless algorithm is sac");
  }
  if (!prior.empty()) {
    require(static_cast<int>(prior.size()) == obs_dim, "prior", toText(prior.size()) + " weights",
            "one weight per observation entry (obs_dim " + toText(obs_dim) + ")");
    for (double w : prior) require(std::isfinite(w), "prior", toText(w), "finite");
    require(algorithm == "sac", "prior", toText(prior), "unset unless algorithm is sac");
    for (std::size_t i = 0; i < mirror.size(); ++i) {
      require(prior[i] == 0.0 || mirror[i] == -1.0, "prior", toText(prior),
              "0 on every entry the mirror keeps (entry " + toText(i) + "), so the mean stays odd");
    }
  }
  require(std::isfinite(prior_weight) && prior_weight >= 0.0, "prior_weight", toText(prior_weight), "finite and >= 0");
  require(prior_weight == 0.0 || !prior.empty(), "prior_weight", toText(prior_weight), "0 unless a prior is set");
  require(std::isfinite(exploration_noise) && exploration_noise >= 0.0, "exploration_noise",
          toText(exploration_noise), "finite and >= 0");
}

CompensatorConfig checkedCompensatorConfig(const CompensatorConfig& config, const std::string& algorithm,
                                           const char* who) {
  config.validate();
  if (config.algorithm != algorithm) {
    throw std::invalid_argument(std::string(who) + ": config.algorithm is '" + config.algorithm + "', not '" +
                                algorithm + "'");
  }
  return config;
}

Eigen::VectorXd normalisedAction(const Eigen::VectorXd& action, double scale, const char* who) {
  if (!(action.array().abs() <= scale * (1.0 + 1e-9)).all()) {
    throw std::invalid_argument(std::string(who) + ": action outside +-" + std::to_string(scale));
  }
  return action / scale;
}

std::unique_ptr<Compensator> makeCompensator(const CompensatorConfig& config) {
  config.validate();
  if (config.algorithm == "sac") return std::make_unique<Sac>(config);
  return std::make_unique<Ddpg>(config);
}

std::string policyFileBytes(const PolicyFileContents& c) {
  BinaryWriter w;
  w.putBytes(std::string(kMagic, sizeof(kMagic)));
  // A policy is written in the lowest version that holds it: a tanh one without a mirror or prior is
  // version 1, byte for byte what earlier builds wrote and read.
  const bool tanh = c.activation == "tanh";
  const std::uint32_t version = !c.prior.empty() ? 4 : !c.mirror.empty() ? 3 : tanh ? 1 : 2;
  w.put(version);
  w.put(static_cast<std::uint32_t>(c.algorithm.size()));
  w.putBytes(c.algorithm);
  w.put(static_cast<std::uint32_t>(c.obs_dim));
  w.put(static_cast<std::uint32_t>(c.act_dim));
  w.put(static_cast<std::uint32_t>(c.hidden_sizes.size()));
  for (int h : c.hidden_sizes) w.put(static_cast<std::uint32_t>(h));
  if (version >= 2) {
    w.put(static_cast<std::uint32_t>(c.activation.size()));
    w.putBytes(c.activation);
  }
  if (version >= 3) w.putArray(c.mirror.data(), c.mirror.size());
  if (version >= 4) w.putArray(c.prior.data(), c.prior.size());
  w.put(c.action_scale);
  w.putArray(c.values.data(), c.values.size());
  return w.finish();
}

void writePolicyFile(const std::string& path, const PolicyFileContents& c) {
  // Written beside the target and renamed, so a crash never leaves half a policy under its name.
  try {
    writeFileAtomically(path, policyFileBytes(c));
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot write policy file " + path + " (" + e.what() + ")");
  }
}

PolicyFileContents parsePolicyFile(const std::string& bytes, const std::string& path) {
  BinaryReader r(bytes, "policy file " + path);
  if (r.bytes(sizeof(kMagic), "the magic") != std::string(kMagic, sizeof(kMagic))) {
    r.fail("is not an asc_fish policy (bad magic)");
  }
  const auto version = r.get<std::uint32_t>("the version");
  if (version < 1 || version > kPolicyFileVersion) {
    r.fail("has format version " + toText(version) + "; this build reads versions 1 to " + toText(kPolicyFileVersion));
  }
  PolicyFileContents c;
  const auto name_len = r.get<std::uint32_t>("the algorithm name");
  if (name_len > 64) r.fail("is corrupted (algorithm name)");
  c.algorithm = r.bytes(name_len, "the algorithm name");
  c.obs_dim = static_cast<int>(r.get<std::uint32_t>("obs_dim"));
  c.act_dim = static_cast<int>(r.get<std::uint32_t>("act_dim"));
  const auto layers = r.get<std::uint32_t>("the layer count");
  if (layers > 64) r.fail("is corrupted (layer count)");
  for (std::uint32_t i = 0; i < layers; ++i) {
    c.hidden_sizes.push_back(static_cast<int>(r.get<std::uint32_t>("the hidden sizes")));
  }
  if (version >= 2) {
    const auto act_len = r.get<std::uint32_t>("the activation");
    if (act_len > 16) r.fail("is corrupted (activation)");
    c.activation = r.bytes(act_len, "the activation");
  }
  if (version >= 3) c.mirror = r.getArray<double>("the mirror");
  if (version >= 4) c.prior = r.getArray<double>("the prior");
  c.action_scale = r.get<double>("action_scale");
  c.values = r.getArray<double>("the values");
  r.verifyChecksum();
  return c;
}

PolicyFileContents readPolicyFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot open policy file " + path);
  return parsePolicyFile(std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>()), path);
}

void checkPolicyMatches(const PolicyFileContents& c, const CompensatorConfig& config,
                        std::size_t expected_values, const std::string& path) {
  const auto sizes = [](int obs, int act, const std::vector<int>& hidden) {
    std::string s = "obs_dim " + toText(obs) + ", act_dim " + toText(act) + ", hidden [";
    for (std::size_t i = 0; i < hidden.size(); ++i) s += (i ? "," : "") + toText(hidden[i]);
    return s + "]";
  };
  if (c.algorithm != config.algorithm) {
    throw std::runtime_error("policy file " + path + " holds a " + c.algorithm +
                             " policy; this compensator is " + config.algorithm);
  }
  if (c.obs_dim != config.obs_dim || c.act_dim != config.act_dim ||
      c.hidden_sizes != config.hidden_sizes) {
    throw std::runtime_error("policy file " + path + " has " +
                             sizes(c.obs_dim, c.act_dim, c.hidden_sizes) +
                             "; this compensator has " +
                             sizes(config.obs_dim, config.act_dim, config.hidden_sizes));
  }
  if (c.activation != config.activation) {
    throw std::runtime_error("policy file " + path + " holds " + c.activation + " networks; this compensator's are " +
                             config.activation);
  }
  if (c.mirror != config.mirror) {
    const auto odd = [](const std::vector<double>& m) { return m.empty() ? std::string("no mirror") : "mirror " + toText(m); };
    throw std::runtime_error("policy file " + path + " has " + odd(c.mirror) + "; this compensator has " + odd(config.mirror));
  }
  if (c.prior != config.prior) {
    const auto prior = [](const std::vector<double>& p) { return p.empty() ? std::string("no prior") : "prior " + toText(p); };
    throw std::runtime_error("policy file " + path + " has " + prior(c.prior) + "; this compensator has " + prior(config.prior));
  }
  if (std::abs(c.action_scale - config.action_scale) > 1e-12 * config.action_scale) {
    throw std::runtime_error("policy file " + path + " was trained with action scale " +
                             toText(c.action_scale) + "; this compensator uses " +
                             toText(config.action_scale));
  }
  if (c.values.size() != expected_values) {
    throw std::runtime_error("policy file " + path + " holds " + toText(c.values.size()) +
                             " parameters; expected " + toText(expected_values));
  }
}

PolicyFileContents policyContents(const std::string& algorithm, const CompensatorConfig& config,
                                  std::vector<double> values) {
  PolicyFileContents c;
  c.algorithm = algorithm;
  c.obs_dim = config.obs_dim;
  c.act_dim = config.act_dim;
  c.hidden_sizes = config.hidden_sizes;
  c.activation = config.activation;
  c.mirror = config.mirror;
  c.prior = config.prior;
  c.action_scale = config.action_scale;
  c.values = std::move(values);
  return c;
}

void savePolicyValues(const std::string& path, const std::string& algorithm, const CompensatorConfig& config,
                      std::vector<double> values) {
  writePolicyFile(path, policyContents(algorithm, config, std::move(values)));
}

std::vector<double> loadPolicyValues(const std::string& path, const CompensatorConfig& config,
                                     std::size_t expected_values) {
  PolicyFileContents c = readPolicyFile(path);
  checkPolicyMatches(c, config, expected_values, path);
  for (double v : c.values) {
    if (!std::isfinite(v)) throw std::runtime_error("policy file " + path + " holds non-finite parameters");
  }
  return std::move(c.values);
}

BinaryWriter beginLearnerFile(const std::string& algorithm, const CompensatorConfig& config,
                              std::vector<double> values) {
  BinaryWriter w;
  w.putBytes(std::string(kLearnerMagic, sizeof(kLearnerMagic)));
  w.put(kLearnerFileVersion);
  w.putString(policyFileBytes(policyContents(algorithm, config, std::move(values))));
  putCompensatorConfig(w, config);
  return w;
}

void writeLearnerFile(const std::string& path, const BinaryWriter& w) {
  try {
    writeFileAtomically(path, w.finish());
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot write learner file " + path + " (" + e.what() + ")");
  }
}

BinaryReader openLearnerFile(const std::string& path, const CompensatorConfig& config, std::size_t expected_values,
                             std::vector<double>& values, std::uint32_t* version_out) {
  BinaryReader r = BinaryReader::fromFile(path, "learner file " + path);
  if (r.bytes(sizeof(kLearnerMagic), "the magic") != std::string(kLearnerMagic, sizeof(kLearnerMagic))) {
    r.fail("is not an asc_fish learner checkpoint (bad magic)");
  }
  const auto version = r.get<std::uint32_t>("the version");
  if (version < 1 || version > kLearnerFileVersion) {
    r.fail("has format version " + toText(version) + "; this build reads versions 1 to " + toText(kLearnerFileVersion));
  }
  PolicyFileContents c = parsePolicyFile(r.getString("the policy"), path);
  checkPolicyMatches(c, config, expected_values, path);
  // The config is for a reader that adopts it (adoptedLearnerConfig); the sizes are checked above.
  if (version >= 2) getCompensatorConfig(r, version);
  values = std::move(c.values);
  *version_out = version;
  return r;
}

}  // namespace asc_fish

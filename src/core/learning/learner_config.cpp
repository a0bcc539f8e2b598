#include "asc_fish/core/learning/learner_config.h"

#include <memory>
#include <sstream>
#include <stdexcept>

#include "asc_fish/core/util/to_text.h"

namespace asc_fish {
namespace {

constexpr char kLearnerMagic[8] = {'A', 'S', 'C', 'F', 'L', 'R', 'N', '\0'};

void putVector(BinaryWriter& w, const std::vector<double>& v) { w.putArray(v.data(), v.size()); }

// The fields in one list, for the difference and the description alike: name and value as text
// (17 digits: two configs that print the same are the same).
std::vector<std::pair<std::string, std::string>> fields(const CompensatorConfig& c) {
  const auto num = [](double v) {
    std::ostringstream o;
    o.precision(17);
    o << v;
    return o.str();
  };
  const auto vec = [&](const std::vector<double>& v) {
    std::string s = "[";
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + num(v[i]);
    return s + "]";
  };
  std::vector<double> hidden(c.hidden_sizes.begin(), c.hidden_sizes.end());
  return {{"algorithm", c.algorithm},
          {"observation", c.observation},
          {"obs_dim", toText(c.obs_dim)},
          {"act_dim", toText(c.act_dim)},
          {"hidden_sizes", vec(hidden)},
          {"activation", c.activation},
          {"mirror", vec(c.mirror)},
          {"prior", vec(c.prior)},
          {"prior_weight", num(c.prior_weight)},
          {"course_weight", num(c.course_weight)},
          {"action_scale", num(c.action_scale)},
          {"lr", num(c.lr)},
          {"batch_size", toText(c.batch_size)},
          {"gamma", num(c.gamma)},
          {"tau", num(c.tau)},
          {"buffer_capacity", toText(c.buffer_capacity)},
          {"update_after", toText(c.update_after)},
          {"random_steps", toText(c.random_steps)},
          {"initial_alpha", num(c.initial_alpha)},
          {"auto_alpha", c.auto_alpha ? "true" : "false"},
          {"target_entropy", num(c.target_entropy)},
          {"initial_log_std", c.initial_log_std ? num(*c.initial_log_std) : "unset"},
          {"exploration_noise", num(c.exploration_noise)},
          {"exploration_correlation", num(c.exploration_correlation)}};
}

}  // namespace

void putCompensatorConfig(BinaryWriter& w, const CompensatorConfig& c) {
  w.putString(c.algorithm);
  w.putString(c.observation);
  w.putString(c.activation);
  w.put(static_cast<std::int32_t>(c.obs_dim));
  w.put(static_cast<std::int32_t>(c.act_dim));
  const std::vector<std::int32_t> hidden(c.hidden_sizes.begin(), c.hidden_sizes.end());
  w.putArray(hidden.data(), hidden.size());
  putVector(w, c.mirror);
  putVector(w, c.prior);
  for (double v : {c.prior_weight, c.course_weight, c.action_scale, c.lr, c.gamma, c.tau, c.initial_alpha,
                   c.target_entropy, c.exploration_noise}) {
    w.put(v);
  }
  w.put(static_cast<std::int64_t>(c.batch_size));
  w.put(static_cast<std::int64_t>(c.buffer_capacity));
  w.put(static_cast<std::int64_t>(c.update_after));
  w.put(static_cast<std::int64_t>(c.random_steps));
  w.put(static_cast<std::uint8_t>(c.auto_alpha));
  w.put(static_cast<std::uint8_t>(c.initial_log_std.has_value()));
  w.put(c.initial_log_std.value_or(0.0));
  w.put(static_cast<std::uint64_t>(c.seed));
  w.put(c.exploration_correlation);
}

CompensatorConfig getCompensatorConfig(BinaryReader& r, std::uint32_t version) {
  CompensatorConfig c;
  c.algorithm = r.getString("the config's algorithm");
  c.observation = r.getString("the config's observation");
  c.activation = r.getString("the config's activation");
  c.obs_dim = r.get<std::int32_t>("the config's obs_dim");
  c.act_dim = r.get<std::int32_t>("the config's act_dim");
  const std::vector<std::int32_t> hidden = r.getArray<std::int32_t>("the config's hidden sizes");
  c.hidden_sizes.assign(hidden.begin(), hidden.end());
  c.mirror = r.getArray<double>("the config's mirror");
  c.prior = r.getArray<double>("the config's prior");
  for (double* v : {&c.prior_weight, &c.course_weight, &c.action_scale, &c.lr, &c.gamma, &c.tau, &c.initial_alpha,
                    &c.target_entropy, &c.exploration_noise}) {
    *v = r.get<double>("the config's numbers");
  }
  c.batch_size = static_cast<int>(r.get<std::int64_t>("the config's batch_size"));
  c.buffer_capacity = static_cast<long>(r.get<std::int64_t>("the config's buffer_capacity"));
  c.update_after = static_cast<long>(r.get<std::int64_t>("the config's update_after"));
  c.random_steps = static_cast<long>(r.get<std::int64_t>("the config's random_steps"));
  c.auto_alpha = r.get<std::uint8_t>("the config's auto_alpha") != 0;
  const bool has_log_std = r.get<std::uint8_t>("the config's initial_log_std") != 0;
  const double log_std = r.get<double>("the config's initial_log_std");
  if (has_log_std) c.initial_log_std = log_std;
  c.seed = r.get<std::uint64_t>("the config's seed");
  if (version >= 3) c.exploration_correlation = r.get<double>("the config's exploration_correlation");
  return c;
}

std::optional<CompensatorConfig> readLearnerConfig(const std::string& path) {
  BinaryReader r = BinaryReader::fromFile(path, "learner file " + path);
  if (r.bytes(sizeof(kLearnerMagic), "the magic") != std::string(kLearnerMagic, sizeof(kLearnerMagic))) {
    r.fail("is not an asc_fish learner checkpoint (bad magic)");
  }
  const auto version = r.get<std::uint32_t>("the version");
  if (version == 1) return std::nullopt;
  if (version > kLearnerFileVersion) {
    r.fail("has format version " + toText(version) + "; this build reads versions 1 to " + toText(kLearnerFileVersion));
  }
  r.getString("the policy");
  return getCompensatorConfig(r, version);
}

std::string compensatorConfigDifference(const CompensatorConfig& a, const CompensatorConfig& b) {
  const auto fa = fields(a), fb = fields(b);
  for (std::size_t i = 0; i < fa.size(); ++i) {
    if (fa[i].second != fb[i].second) return fa[i].first + " " + fa[i].second + " / " + fb[i].second;
  }
  return "";
}

std::string describeCompensatorConfig(const CompensatorConfig& c) {
  std::ostringstream o;
  o << c.algorithm << ", " << c.observation << " observation" << (c.mirror.empty() ? "" : ", mirror")
    << (c.prior.empty() ? "" : ", prior (weight " + toText(c.prior_weight) + ")") << ", k_l " << toText(c.action_scale)
    << ", lr " << toText(c.lr) << ", hidden " << toText(c.hidden_sizes)
    << (c.exploration_correlation == 0.0 ? "" : ", exploring noise correlated " + toText(c.exploration_correlation));
  return o.str();
}

CompensatorConfig adoptedLearnerConfig(const CompensatorConfig& own, const std::optional<CompensatorConfig>& file,
                                       bool learning, const std::string& path) {
  if (!file) return own;
  const std::string difference = compensatorConfigDifference(*file, own);
  if (difference.empty()) return *file;
  if (learning) {
    throw std::runtime_error("learner file " + path + " was made with " + describeCompensatorConfig(*file) +
                             "; this learner learns with " + describeCompensatorConfig(own) + " (" + difference +
                             "): switch learning off to take the file's");
  }
  return *file;
}

std::string learnerFileInConfig(const std::string& path, const CompensatorConfig& own, const std::string& to) {
  const std::optional<CompensatorConfig> file = readLearnerConfig(path);
  if (file && compensatorConfigDifference(*file, own).empty()) return path;
  const std::unique_ptr<Compensator> learner = makeCompensator(own);
  learner->loadLearner(path);
  learner->saveLearner(to);
  return to;
}

}  // namespace asc_fish

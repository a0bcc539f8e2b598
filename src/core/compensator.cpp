#include "asc_fish/core/compensator.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

#include "asc_fish/core/ddpg.h"
#include "asc_fish/core/sac.h"

namespace asc_fish {

namespace {

template <typename T>
std::string str(const T& v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

void require(bool ok, const std::string& field, const std::string& value, const std::string& rule) {
  if (!ok) {
    throw std::invalid_argument("compensator config: " + field + " = " + value + " is invalid (" +
                                rule + ")");
  }
}

constexpr char kMagic[8] = {'A', 'S', 'C', 'F', 'P', 'O', 'L', '\0'};

std::uint64_t fnv1a(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

template <typename T>
void put(std::string& out, const T& v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  out.append(b, sizeof(T));
}

// Reads fixed-size fields from the file's bytes; running past the end means a truncated file.
class Reader {
 public:
  Reader(const std::string& bytes, const std::string& path) : bytes_(bytes), path_(path) {}
  template <typename T>
  T get(const char* what) {
    if (pos_ + sizeof(T) > bytes_.size()) {
      throw std::runtime_error("policy file " + path_ + " is truncated (ends inside " + what +
                               " at byte " + str(pos_) + " of " + str(bytes_.size()) + ")");
    }
    T v;
    std::memcpy(&v, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  std::string bytes(std::size_t n, const char* what) {
    if (pos_ + n > bytes_.size()) {
      throw std::runtime_error("policy file " + path_ + " is truncated (ends inside " + what + ")");
    }
    std::string s = bytes_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  std::size_t pos() const { return pos_; }
  std::size_t remaining() const { return bytes_.size() - pos_; }

 private:
  const std::string& bytes_;
  const std::string& path_;
  std::size_t pos_ = 0;
};

}  // namespace

void CompensatorConfig::validate() const {
  require(algorithm == "sac" || algorithm == "ddpg", "algorithm", "'" + algorithm + "'",
          "one of sac, ddpg");
  require(obs_dim >= 1, "obs_dim", str(obs_dim), ">= 1");
  require(act_dim >= 1, "act_dim", str(act_dim), ">= 1");
  require(!hidden_sizes.empty() && hidden_sizes.size() <= 8, "hidden_sizes",
          str(hidden_sizes.size()) + " layers", "1 to 8 layers");
  for (int h : hidden_sizes) require(h >= 1 && h <= 1024, "hidden_sizes", str(h), "1 to 1024 units");
  require(std::isfinite(action_scale) && action_scale > 0.0, "action_scale", str(action_scale),
          "finite and > 0");
  require(std::isfinite(lr) && lr > 0.0 && lr < 1.0, "lr", str(lr), "in (0, 1)");
  require(batch_size >= 1 && batch_size <= 65536, "batch_size", str(batch_size), "1 to 65536");
  require(gamma >= 0.0 && gamma < 1.0, "gamma", str(gamma), "in [0, 1)");
  require(tau > 0.0 && tau <= 1.0, "tau", str(tau), "in (0, 1]");
  require(buffer_capacity >= 1, "buffer_capacity", str(buffer_capacity), ">= 1");
  require(update_after >= 0, "update_after", str(update_after), ">= 0");
  require(random_steps >= 0, "random_steps", str(random_steps), ">= 0");
  require(std::isfinite(initial_alpha) && initial_alpha > 0.0, "initial_alpha",
          str(initial_alpha), "finite and > 0");
  require(std::isfinite(target_entropy), "target_entropy", str(target_entropy), "finite");
  require(std::isfinite(exploration_noise) && exploration_noise >= 0.0, "exploration_noise",
          str(exploration_noise), "finite and >= 0");
}

std::unique_ptr<Compensator> makeCompensator(const CompensatorConfig& config) {
  config.validate();
  if (config.algorithm == "sac") return std::make_unique<Sac>(config);
  return std::make_unique<Ddpg>(config);
}

void writePolicyFile(const std::string& path, const PolicyFileContents& c) {
  std::string out(kMagic, sizeof(kMagic));
  put(out, kPolicyFileVersion);
  put(out, static_cast<std::uint32_t>(c.algorithm.size()));
  out += c.algorithm;
  put(out, static_cast<std::uint32_t>(c.obs_dim));
  put(out, static_cast<std::uint32_t>(c.act_dim));
  put(out, static_cast<std::uint32_t>(c.hidden_sizes.size()));
  for (int h : c.hidden_sizes) put(out, static_cast<std::uint32_t>(h));
  put(out, c.action_scale);
  put(out, static_cast<std::uint64_t>(c.values.size()));
  for (double v : c.values) put(out, v);
  put(out, fnv1a(out));
  // Written beside the target and renamed, so a crash never leaves half a policy under its name.
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw std::runtime_error("cannot write policy file " + path + " (cannot open " + tmp + ")");
    f.write(out.data(), static_cast<std::streamsize>(out.size()));
    if (!f) throw std::runtime_error("cannot write policy file " + path + " (write failed)");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write policy file " + path + " (rename failed: " +
                             std::strerror(errno) + ")");
  }
}

PolicyFileContents readPolicyFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot open policy file " + path);
  const std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  Reader r(bytes, path);
  if (r.bytes(sizeof(kMagic), "the magic") != std::string(kMagic, sizeof(kMagic))) {
    throw std::runtime_error("policy file " + path + " is not an asc_fish policy (bad magic)");
  }
  const auto version = r.get<std::uint32_t>("the version");
  if (version != kPolicyFileVersion) {
    throw std::runtime_error("policy file " + path + " has format version " + str(version) +
                             "; this build reads version " + str(kPolicyFileVersion));
  }
  PolicyFileContents c;
  const auto name_len = r.get<std::uint32_t>("the algorithm name");
  if (name_len > 64) throw std::runtime_error("policy file " + path + " is corrupted (algorithm name)");
  c.algorithm = r.bytes(name_len, "the algorithm name");
  c.obs_dim = static_cast<int>(r.get<std::uint32_t>("obs_dim"));
  c.act_dim = static_cast<int>(r.get<std::uint32_t>("act_dim"));
  const auto layers = r.get<std::uint32_t>("the layer count");
  if (layers > 64) throw std::runtime_error("policy file " + path + " is corrupted (layer count)");
  for (std::uint32_t i = 0; i < layers; ++i) {
    c.hidden_sizes.push_back(static_cast<int>(r.get<std::uint32_t>("the hidden sizes")));
  }
  c.action_scale = r.get<double>("action_scale");
  const auto count = r.get<std::uint64_t>("the value count");
  if (count > r.remaining() / sizeof(double)) {
    throw std::runtime_error("policy file " + path + " is truncated (declares " + str(count) +
                             " values, holds " + str(r.remaining() / sizeof(double)) + ")");
  }
  c.values.resize(count);
  for (auto& v : c.values) v = r.get<double>("the values");
  const std::size_t hashed = r.pos();
  const auto hash = r.get<std::uint64_t>("the checksum");
  if (r.remaining() != 0) {
    throw std::runtime_error("policy file " + path + " has " + str(r.remaining()) +
                             " unexpected bytes after the checksum");
  }
  if (hash != fnv1a(bytes.substr(0, hashed))) {
    throw std::runtime_error("policy file " + path + " is corrupted (checksum mismatch)");
  }
  return c;
}

void checkPolicyMatches(const PolicyFileContents& c, const CompensatorConfig& config,
                        std::size_t expected_values, const std::string& path) {
  const auto sizes = [](int obs, int act, const std::vector<int>& hidden) {
    std::string s = "obs_dim " + str(obs) + ", act_dim " + str(act) + ", hidden [";
    for (std::size_t i = 0; i < hidden.size(); ++i) s += (i ? "," : "") + str(hidden[i]);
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
  if (std::abs(c.action_scale - config.action_scale) > 1e-12 * config.action_scale) {
    throw std::runtime_error("policy file " + path + " was trained with action scale " +
                             str(c.action_scale) + "; this compensator uses " +
                             str(config.action_scale));
  }
  if (c.values.size() != expected_values) {
    throw std::runtime_error("policy file " + path + " holds " + str(c.values.size()) +
                             " parameters; expected " + str(expected_values));
  }
}

void savePolicyValues(const std::string& path, const std::string& algorithm, const CompensatorConfig& config,
                      std::vector<double> values) {
  PolicyFileContents c;
  c.algorithm = algorithm;
  c.obs_dim = config.obs_dim;
  c.act_dim = config.act_dim;
  c.hidden_sizes = config.hidden_sizes;
  c.action_scale = config.action_scale;
  c.values = std::move(values);
  writePolicyFile(path, c);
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

}  // namespace asc_fish

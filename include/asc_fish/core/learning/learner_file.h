#pragma once
// The learner checkpoint's body, shared by Sac and Ddpg (they differ only in their networks and
// optimisers): the policy values, each optimiser's moments, the replay buffer, the random stream
// and the step and update counters, in that order (format: compensator.h).
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "asc_fish/core/learning/adam.h"
#include "asc_fish/core/learning/compensator.h"
#include "asc_fish/core/util/random.h"
#include "asc_fish/core/learning/replay_buffer.h"

namespace asc_fish {

template <typename S>
struct LearnerRefs {
  std::vector<Adam<S>*> optimisers;
  ReplayBuffer<S>* buffer;
  Rng* rng;
  long* steps_seen;
  long* updates;
  std::vector<double>* noise;  // the exploring noise's last value (empty: none drawn yet)
};

template <typename S>
void saveLearnerFile(const std::string& path, const std::string& algorithm, const CompensatorConfig& config,
                     std::vector<double> values, const std::vector<const Adam<S>*>& optimisers,
                     const ReplayBuffer<S>& buffer, const Rng& rng, long steps_seen, long updates,
                     const std::vector<double>& noise) {
  BinaryWriter w = beginLearnerFile(algorithm, config, std::move(values));
  for (const Adam<S>* opt : optimisers) opt->save(w);
  buffer.save(w);
  w.putString(rng.state());
  w.put(static_cast<std::int64_t>(steps_seen));
  w.put(static_cast<std::int64_t>(updates));
  w.putArray(noise.data(), noise.size());
  writeLearnerFile(path, w);
}

// Reads everything into copies first and only then assigns: a refused file changes nothing.
// Returns the policy values for the caller to unpack into its networks.
template <typename S>
std::vector<double> loadLearnerFile(const std::string& path, const CompensatorConfig& config,
                                    std::size_t expected_values, const LearnerRefs<S>& l) {
  std::vector<double> values;
  std::uint32_t version = 0;
  BinaryReader r = openLearnerFile(path, config, expected_values, values, &version);
  for (double v : values) {
    if (!std::isfinite(v)) r.fail("holds non-finite parameters");
  }
  std::vector<Adam<S>> optimisers;
  for (const Adam<S>* opt : l.optimisers) {
    optimisers.push_back(*opt);
    optimisers.back().load(r);
  }
  ReplayBuffer<S> buffer = *l.buffer;
  buffer.load(r);
  Rng rng = *l.rng;
  if (!rng.setState(r.getString("the random stream"))) r.fail("is corrupted (random stream)");
  const auto steps_seen = r.get<std::int64_t>("the step count");
  const auto updates = r.get<std::int64_t>("the update count");
  const std::vector<double> noise = version >= 3 ? r.getArray<double>("the exploring noise") : std::vector<double>();
  if (!noise.empty() && static_cast<int>(noise.size()) != config.act_dim) r.fail("is corrupted (exploring noise)");
  r.verifyChecksum();
  for (std::size_t i = 0; i < optimisers.size(); ++i) *l.optimisers[i] = std::move(optimisers[i]);
  *l.buffer = std::move(buffer);
  *l.rng = rng;
  *l.steps_seen = static_cast<long>(steps_seen);
  *l.updates = static_cast<long>(updates);
  *l.noise = noise;
  return values;
}

}  // namespace asc_fish

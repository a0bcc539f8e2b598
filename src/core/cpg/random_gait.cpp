#include "asc_fish/core/cpg/random_gait.h"

#include <random>
#include <stdexcept>

namespace asc_fish {

CpgParams randomCpgParams(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const CpgVector& lo = CpgParams::lowerBounds();
  const CpgVector& hi = CpgParams::upperBounds();
  Eigen::VectorXd v(kNumCpgParams);
  for (int i = 0; i < kNumCpgParams; ++i) v[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
  return CpgParams::fromVector(v);
}

std::string handGaitPath() { return std::string(ASC_FISH_SOURCE_DIR) + "/config/cpg_hand_gait.yaml"; }

CpgParams initialGait(const std::string& init, std::uint64_t training_seed) {
  if (init == "hand") return loadCpgParams(handGaitPath());
  if (init == "random") return randomCpgParams(training_seed);
  const std::string prefix = "random:";
  if (init.compare(0, prefix.size(), prefix) == 0) {
    const std::string n = init.substr(prefix.size());
    // std::stoull would take "-1" (as 2^64 - 1) and "7x" (as 7): a seed is all digits.
    const bool digits = !n.empty() && n.size() <= 19 && n.find_first_not_of("0123456789") == std::string::npos;
    if (!digits) {
      throw std::invalid_argument("init '" + init + "': random:N needs a whole number N >= 0 (the gait's seed)");
    }
    return randomCpgParams(std::stoull(n));
  }
  return loadCpgParams(init);
}

}  // namespace asc_fish

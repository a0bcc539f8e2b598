#include "asc_fish/core/cpg/random_gait.h"

#include <random>

namespace asc_fish {

CpgParams randomCpgParams(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const CpgVector& lo = CpgParams::lowerBounds();
  const CpgVector& hi = CpgParams::upperBounds();
  Eigen::VectorXd v(kNumCpgParams);
  for (int i = 0; i < kNumCpgParams; ++i) v[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
  return CpgParams::fromVector(v);
}

}  // namespace asc_fish

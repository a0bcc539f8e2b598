#include "asc_fish/core/cpg/bearing_family.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace asc_fish {

CpgParams mirroredCpg(const CpgParams& p) {
  CpgParams m = p;
  m.offset = -p.offset;
  return m;
}

void BearingFamily::validate() const {
  straight.validate();
  left.validate();
  if (!std::isfinite(saturation) || saturation <= 0.0) {
    throw std::invalid_argument("BearingFamily: saturation must be finite and > 0");
  }
}

CpgParams BearingFamily::at(double bearing) const {
  const double w = std::min(std::abs(bearing) / saturation, 1.0);
  const CpgParams turn = bearing >= 0.0 ? left : mirroredCpg(left);
  return CpgParams::fromVector(straight.toVector() + w * (turn.toVector() - straight.toVector()));
}

}  // namespace asc_fish

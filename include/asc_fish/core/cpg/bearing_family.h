#pragma once
// BearingFamily: one CPG controller for any target: CPG sets trained for a few
// bearings on the left side (set 0 swims straight, the others turn left ever harder), and the right
// side as the left one mirrored (the fish is left-right symmetric: q -> -q is o + A sin(wt + p) ->
// -o + A sin(wt + p + pi), the same wave half a period later about the negated offset, so in steady
// swimming the mirror of a gait is the gait with its offsets negated). Each tick the parameters are
// blended by the bearing e to the target (left positive): set i runs alone at |e| = its bearing,
// between two sets' bearings the parameters are interpolated linearly, beyond the last set's bearing
// (the saturation) the last set runs alone. For e < 0 the turning sets are mirrored; set 0 is not (it
// is the gait at e = 0 from both sides, so the blend is continuous). The Hopf CPG takes new
// parameters without a jump, so the command is as smooth as the bearing.
//
// Family file (docs/formats.md "Family file"; train_family writes it, cpg_global and evaluate_family
// read it):
//   sets:                       # bearings ascending, the first 0
//     - bearing_deg: 0
//       trained_for: [2.5, 0.0] # optional: the target its training reached from rest at the origin
//       cpg: {amplitude: [...], frequency: [...], phase: [...], offset: [...]}
//     - ...
#include <string>
#include <vector>

#include "asc_fish/core/cpg/cpg_params.h"
#include "asc_fish/core/sim/fish_types.h"

namespace asc_fish {

// Offsets negated: the gait's mirror image.
CpgParams mirroredCpg(const CpgParams& p);

struct FamilySet {
  double bearing = 0.0;  // rad, >= 0: where this set runs alone
  CpgParams params;
  bool has_target = false;  // trained_for, for the record
  Eigen::Vector2d trained_for = Eigen::Vector2d::Zero();
};

struct BearingFamily {
  std::vector<FamilySet> sets;

  // Throws std::invalid_argument naming the set: none, a first bearing other than 0, bearings not
  // strictly ascending or not finite, an invalid gait (CpgParamError).
  void validate() const;
  CpgParams at(double bearing) const;
};

// The two-set family of the first measurement: straight at 0, the left turn alone from `saturation` (rad).
BearingFamily twoSetFamily(const CpgParams& straight, const CpgParams& left, double saturation);

// Throws std::invalid_argument prefixed with `origin` naming the key (sets[i].bearing_deg, ...).
BearingFamily bearingFamilyFromYaml(const YAML::Node& node, const std::string& origin);
BearingFamily loadBearingFamily(const std::string& path);
// True when the YAML file is a map with key `sets` (a family file, not CPG parameters); false for
// anything else, including a file that cannot be read (its own loader then names the problem).
bool isBearingFamilyFile(const std::string& path);
std::string bearingFamilyToYaml(const BearingFamily& family, const std::string& comment = "");
// Atomic (a reader never sees half a file).
void saveBearingFamily(const std::string& path, const BearingFamily& family, const std::string& comment = "");

}  // namespace asc_fish

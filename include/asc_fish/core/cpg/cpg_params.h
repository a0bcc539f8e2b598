#pragma once
// CpgParams: the 16 parameters of the global module (paper III-A), four per joint.
//
// Vector order (fixed; ES, YAML and the services all use it):
//   [ amplitude 1..4 | frequency 1..4 | phase 1..4 | offset 1..4 ]   (index = 4 * kind + joint)
// Units and bounds (see bounds()):
//   amplitude  rad  [0, 0.6]      the limit-cycle radius of the joint's oscillator
//   frequency  Hz   [0.2, 3.0]    the oscillator's own frequency
//   phase      rad  [-pi, pi]     joint1: phase of joint1 against the CPG clock (zero at reset);
//                                 joint i > 1: lag of joint i behind joint i-1 (positive = a wave
//                                 travelling from head to tail)
//   offset     rad  [-0.27, 0.27] the bias the joint swings about
// Amplitude and offset bounds are chosen so that |offset| + amplitude <= 0.87 < kJointLimit: every
// parameter set in the box produces commands inside the servo limits without clamping.
#include <Eigen/Core>
#include <array>
#include <stdexcept>
#include <string>

#include "asc_fish/core/sim/fish_types.h"

namespace YAML {
class Node;
}

namespace asc_fish {

constexpr int kNumCpgParams = 4 * kNumJoints;
using CpgVector = Eigen::Matrix<double, kNumCpgParams, 1>;

// Thrown for a parameter that is missing, non-finite or out of bounds; the message names it.
class CpgParamError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct CpgParams {
  enum Kind { kAmplitude = 0, kFrequency = 1, kPhase = 2, kOffset = 3 };

  JointVector amplitude = JointVector::Constant(0.3);
  JointVector frequency = JointVector::Constant(1.0);
  JointVector phase = JointVector::Zero();
  JointVector offset = JointVector::Zero();

  // Throws CpgParamError naming the first bad parameter and its value.
  void validate() const;
  CpgVector toVector() const;
  // Validates: a vector outside the bounds, or of a size other than 16, is refused.
  static CpgParams fromVector(const Eigen::VectorXd& v);

  // Bounds of each entry of the vector, in the vector order.
  static const CpgVector& lowerBounds();
  static const CpgVector& upperBounds();
  // "amplitude[2] (joint3)"-style name of vector entry i, for messages.
  static std::string name(int index);
  static const char* kindName(Kind kind);

  // base + sigma * eps in the normalised space of the box (each entry scaled by its half range, as
  // EvolutionStrategy does), clipped to the box. sigma >= 0 and eps finite, else CpgParamError.
  static CpgParams perturbed(const CpgParams& base, const CpgVector& eps, double sigma);

  bool operator==(const CpgParams& o) const;
  bool operator!=(const CpgParams& o) const { return !(*this == o); }
};

// YAML layout: four lists of four numbers (joint1..joint4), keys amplitude, frequency, phase, offset.
// `origin` (a file name) prefixes error messages. Throws CpgParamError naming the key.
CpgParams cpgParamsFromYaml(const YAML::Node& node, const std::string& origin);
CpgParams loadCpgParams(const std::string& path);
std::string cpgParamsToYaml(const CpgParams& params, const std::string& comment = "");
// Writes to `path` atomically (a temporary file next to it, then rename), so a reader never sees
// half a file. Throws std::runtime_error on an I/O failure.
void saveCpgParams(const std::string& path, const CpgParams& params, const std::string& comment = "");

}  // namespace asc_fish

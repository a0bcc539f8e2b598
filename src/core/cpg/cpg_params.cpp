#include "asc_fish/core/cpg/cpg_params.h"

#include "asc_fish/core/util/atomic_file.h"
#include "asc_fish/core/util/yaml_file.h"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace asc_fish {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kAmplitudeMax = 0.6;
constexpr double kOffsetMax = 0.27;
static_assert(kAmplitudeMax + kOffsetMax < kJointLimit, "CPG box must fit inside the joint limits");

const char* const kKindNames[4] = {"amplitude", "frequency", "phase", "offset"};

CpgVector makeBounds(bool upper) {
  CpgVector b;
  for (int j = 0; j < kNumJoints; ++j) {
    b(CpgParams::kAmplitude * kNumJoints + j) = upper ? kAmplitudeMax : 0.0;
    b(CpgParams::kFrequency * kNumJoints + j) = upper ? 3.0 : 0.2;
    b(CpgParams::kPhase * kNumJoints + j) = upper ? kPi : -kPi;
    b(CpgParams::kOffset * kNumJoints + j) = upper ? kOffsetMax : -kOffsetMax;
  }
  return b;
}

// Shortest text that reads back as the same double (messages stay readable, files stay exact).
std::string formatDouble(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, res.ptr);
}

}  // namespace

const CpgVector& CpgParams::lowerBounds() {
  static const CpgVector b = makeBounds(false);
  return b;
}

const CpgVector& CpgParams::upperBounds() {
  static const CpgVector b = makeBounds(true);
  return b;
}

const char* CpgParams::kindName(Kind kind) { return kKindNames[kind]; }

std::string CpgParams::name(int index) {
  if (index < 0 || index >= kNumCpgParams) return "cpg[" + std::to_string(index) + "]";
  const int kind = index / kNumJoints;
  const int joint = index % kNumJoints;
  return std::string(kKindNames[kind]) + "[" + std::to_string(joint) + "] (" +
         jointNames()[joint] + ")";
}

CpgVector CpgParams::toVector() const {
  CpgVector v;
  v << amplitude, frequency, phase, offset;
  return v;
}

void CpgParams::validate() const {
  const CpgVector v = toVector();
  const CpgVector& lo = lowerBounds();
  const CpgVector& hi = upperBounds();
  for (int i = 0; i < kNumCpgParams; ++i) {
    if (!std::isfinite(v(i))) {
      throw CpgParamError("CPG parameter " + name(i) + " = " + formatDouble(v(i)) +
                          " is not finite");
    }
    if (v(i) < lo(i) || v(i) > hi(i)) {
      throw CpgParamError("CPG parameter " + name(i) + " = " + formatDouble(v(i)) +
                          " is outside [" + formatDouble(lo(i)) + ", " + formatDouble(hi(i)) +
                          "]");
    }
  }
}

CpgParams CpgParams::fromVector(const Eigen::VectorXd& v) {
  if (v.size() != kNumCpgParams) {
    throw CpgParamError("CPG parameter vector has " + std::to_string(v.size()) +
                        " entries, expected " + std::to_string(kNumCpgParams));
  }
  CpgParams p;
  p.amplitude = v.segment<kNumJoints>(kAmplitude * kNumJoints);
  p.frequency = v.segment<kNumJoints>(kFrequency * kNumJoints);
  p.phase = v.segment<kNumJoints>(kPhase * kNumJoints);
  p.offset = v.segment<kNumJoints>(kOffset * kNumJoints);
  p.validate();
  return p;
}

CpgParams CpgParams::perturbed(const CpgParams& base, const CpgVector& eps, double sigma) {
  if (!std::isfinite(sigma) || sigma < 0.0) {
    throw CpgParamError("exploration sigma = " + formatDouble(sigma) + " must be finite and >= 0");
  }
  if (!eps.allFinite()) throw CpgParamError("exploration noise is not finite");
  base.validate();
  const CpgVector half = 0.5 * (upperBounds() - lowerBounds());
  const CpgVector v = (base.toVector() + sigma * eps.cwiseProduct(half)).cwiseMax(lowerBounds()).cwiseMin(upperBounds());
  return fromVector(v);
}

bool CpgParams::operator==(const CpgParams& o) const { return toVector() == o.toVector(); }

CpgParams cpgParamsFromYaml(const YAML::Node& node, const std::string& origin) {
  if (!node.IsMap()) throw CpgParamError(origin + ": CPG parameters must be a map");
  CpgParams p;
  JointVector* fields[4] = {&p.amplitude, &p.frequency, &p.phase, &p.offset};
  for (int k = 0; k < 4; ++k) {
    const std::string key = kKindNames[k];
    const YAML::Node list = node[key];
    if (!list) throw CpgParamError(origin + ": missing key '" + key + "'");
    if (!list.IsSequence() || list.size() != static_cast<std::size_t>(kNumJoints)) {
      throw CpgParamError(origin + ": key '" + key + "' must be a list of " +
                          std::to_string(kNumJoints) + " numbers (joint1..joint4)");
    }
    for (int j = 0; j < kNumJoints; ++j) {
      try {
        (*fields[k])(j) = list[j].as<double>();
      } catch (const YAML::Exception&) {
        throw CpgParamError(origin + ": key '" + key + "[" + std::to_string(j) +
                            "]' is not a number: '" + list[j].as<std::string>("?") + "'");
      }
    }
  }
  validateFrom<CpgParamError>(p, origin);
  return p;
}

CpgParams loadCpgParams(const std::string& path) {
  return cpgParamsFromYaml(loadYamlFile<CpgParamError>(path, "CPG parameters"), path);
}

std::string cpgParamsToYaml(const CpgParams& params, const std::string& comment) {
  std::ostringstream out;
  if (!comment.empty()) {
    std::istringstream lines(comment);
    for (std::string line; std::getline(lines, line);) out << "# " << line << "\n";
  }
  out << "# CPG parameters, joint1..joint4 (see docs/cpg_es.md for units and bounds)\n";
  const JointVector* fields[4] = {&params.amplitude, &params.frequency, &params.phase,
                                  &params.offset};
  const char* units[4] = {"rad", "Hz", "rad", "rad"};
  for (int k = 0; k < 4; ++k) {
    out << kKindNames[k] << ": [";
    for (int j = 0; j < kNumJoints; ++j) out << (j ? ", " : "") << formatDouble((*fields[k])(j));
    out << "]  # " << units[k] << "\n";
  }
  return out.str();
}

void saveCpgParams(const std::string& path, const CpgParams& params, const std::string& comment) {
  params.validate();
  writeFileAtomically(path, cpgParamsToYaml(params, comment));
}

}  // namespace asc_fish

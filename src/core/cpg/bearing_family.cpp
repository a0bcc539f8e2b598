#include "asc_fish/core/cpg/bearing_family.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "asc_fish/core/util/atomic_file.h"
#include "asc_fish/core/util/to_text.h"
#include "asc_fish/core/util/yaml_file.h"

namespace asc_fish {
namespace {

constexpr double kDeg = M_PI / 180.0;

std::string setName(std::size_t i) { return "sets[" + std::to_string(i) + "]"; }

}  // namespace

CpgParams mirroredCpg(const CpgParams& p) {
  CpgParams m = p;
  m.offset = -p.offset;
  return m;
}

void BearingFamily::validate() const {
  if (sets.empty()) throw std::invalid_argument("BearingFamily: no sets (at least one, at bearing 0)");
  for (std::size_t i = 0; i < sets.size(); ++i) {
    const double b = sets[i].bearing;
    if (!std::isfinite(b)) throw std::invalid_argument("BearingFamily: " + setName(i) + ".bearing = " + toText(b, 12) + " is not finite");
    if (i == 0 && b != 0.0) throw std::invalid_argument("BearingFamily: sets[0].bearing = " + toText(b, 12) + " must be 0 (the straight set)");
    if (i > 0 && !(b > sets[i - 1].bearing)) {
      throw std::invalid_argument("BearingFamily: " + setName(i) + ".bearing = " + toText(b, 12) +
                                  " must be greater than the previous set's " + toText(sets[i - 1].bearing, 12));
    }
    try {
      sets[i].params.validate();
    } catch (const CpgParamError& e) {
      throw CpgParamError("BearingFamily: " + setName(i) + ": " + e.what());
    }
  }
}

CpgParams BearingFamily::at(double bearing) const {
  const double e = std::abs(bearing);
  const auto side = [&](std::size_t i) {
    return bearing >= 0.0 || i == 0 ? sets[i].params.toVector() : mirroredCpg(sets[i].params).toVector();
  };
  std::size_t i = 0;
  while (i + 1 < sets.size() && e >= sets[i + 1].bearing) ++i;
  if (i + 1 == sets.size()) return CpgParams::fromVector(side(i));
  const double w = (e - sets[i].bearing) / (sets[i + 1].bearing - sets[i].bearing);
  const CpgVector a = side(i), b = side(i + 1);
  return CpgParams::fromVector(a + w * (b - a));
}

BearingFamily twoSetFamily(const CpgParams& straight, const CpgParams& left, double saturation) {
  if (!std::isfinite(saturation) || saturation <= 0.0) {
    throw std::invalid_argument("BearingFamily: saturation = " + toText(saturation, 12) + " must be finite and > 0");
  }
  BearingFamily f;
  f.sets = {{0.0, straight}, {saturation, left}};
  f.validate();
  return f;
}

BearingFamily bearingFamilyFromYaml(const YAML::Node& node, const std::string& origin) {
  if (!node.IsMap()) throw std::invalid_argument(origin + ": a family file must be a map with key 'sets'");
  refuseUnknownKeys<std::invalid_argument>(node, {"sets"}, origin);
  const YAML::Node sets = node["sets"];
  if (!sets || !sets.IsSequence() || sets.size() == 0) {
    throw std::invalid_argument(origin + ": 'sets' must be a non-empty list (the first at bearing_deg 0)");
  }
  BearingFamily f;
  for (std::size_t i = 0; i < sets.size(); ++i) {
    const YAML::Node s = sets[i];
    const std::string key = setName(i);
    if (!s.IsMap()) throw std::invalid_argument(origin + ": " + key + " must be a map");
    refuseUnknownKeys<std::invalid_argument>(s, {"bearing_deg", "trained_for", "cpg"}, origin, key + ".");
    FamilySet set;
    try {
      set.bearing = s["bearing_deg"].as<double>() * kDeg;
    } catch (const YAML::Exception&) {
      throw std::invalid_argument(origin + ": " + key + ".bearing_deg is missing or not a number");
    }
    if (!std::isfinite(set.bearing)) throw std::invalid_argument(origin + ": " + key + ".bearing_deg is not finite");
    if (!s["cpg"]) throw std::invalid_argument(origin + ": " + key + ".cpg is missing");
    set.params = cpgParamsFromYaml(s["cpg"], origin + ": " + key + ".cpg");
    if (const YAML::Node t = s["trained_for"]) {
      try {
        set.trained_for = Eigen::Vector2d(t[0].as<double>(), t[1].as<double>());
      } catch (const YAML::Exception&) {
        throw std::invalid_argument(origin + ": " + key + ".trained_for must be [x, y] (m)");
      }
      if (t.size() != 2 || !set.trained_for.allFinite()) {
        throw std::invalid_argument(origin + ": " + key + ".trained_for must be two finite numbers [x, y] (m)");
      }
      set.has_target = true;
    }
    f.sets.push_back(set);
  }
  try {
    f.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(origin + ": " + e.what());
  }
  return f;
}

BearingFamily loadBearingFamily(const std::string& path) {
  return bearingFamilyFromYaml(loadYamlFile<std::invalid_argument>(path, "a family file"), path);
}

bool isBearingFamilyFile(const std::string& path) {
  try {
    const YAML::Node n = YAML::LoadFile(path);
    return n.IsMap() && n["sets"];
  } catch (const YAML::Exception&) {
    return false;
  }
}

std::string bearingFamilyToYaml(const BearingFamily& family, const std::string& comment) {
  family.validate();
  std::ostringstream out;
  std::istringstream lines(comment);
  for (std::string line; std::getline(lines, line);) out << "# " << line << "\n";
  out << "# A controller family (docs/formats.md \"Family file\"): CPG sets blended by the bearing to the\n"
         "# target; set i runs alone at bearing_deg, the right side is the left side mirrored.\n";
  out << "sets:\n";
  for (const FamilySet& s : family.sets) {
    out << "  - bearing_deg: " << toText(s.bearing / kDeg, 12) << "\n";
    if (s.has_target) out << "    trained_for: [" << toText(s.trained_for.x(), 12) << ", " << toText(s.trained_for.y(), 12) << "]\n";
    out << "    cpg:\n";
    std::istringstream cpg(cpgParamsToYaml(s.params));
    for (std::string line; std::getline(cpg, line);) {
      if (!line.empty() && line[0] != '#') out << "      " << line << "\n";
    }
  }
  return out.str();
}

void saveBearingFamily(const std::string& path, const BearingFamily& family, const std::string& comment) {
  writeFileAtomically(path, bearingFamilyToYaml(family, comment));
}

}  // namespace asc_fish

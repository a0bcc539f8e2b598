#include "asc_fish/core/training/path_controller.h"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "asc_fish/core/episode/path.h"
#include "asc_fish/core/learning/compensator_observation.h"
#include "asc_fish/core/training/results_io.h"
#include "asc_fish/core/util/atomic_file.h"

namespace fs = std::filesystem;

namespace asc_fish {
SegmentController segmentControllerFromResults(const std::string& dir, const Eigen::Vector2d& waypoint) {
  SegmentController c;
  c.waypoint = waypoint;
  c.cpg_params_file = fs::absolute(fs::path(dir) / "cpg_params.yaml").string();
  if (!fs::exists(c.cpg_params_file)) throw std::runtime_error("results folder '" + dir + "' has no cpg_params.yaml");
  c.params = loadCpgParams(c.cpg_params_file);
  if (readFinalUsesCompensator(dir)) {
    c.policy_file = fs::absolute(fs::path(dir) / "policy.bin").string();
    if (!fs::exists(c.policy_file)) throw std::runtime_error("results folder '" + dir + "' has no policy.bin");
  }
  return c;
}

PathController loadPathController(const std::string& dir) {
  const std::string file = (fs::path(dir) / "segments.yaml").string();
  if (!fs::exists(file)) {
    throw std::runtime_error("'" + dir + "' is not a path results folder: it has no segments.yaml (train_path writes it)");
  }
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(file + ": " + e.what());
  }
  PathController c;
  if (!root["path"]) throw std::runtime_error(file + ": missing key 'path'");
  c.path = loadTaskSpec((fs::path(dir) / root["path"].as<std::string>()).string());
  validatePath(c.path);
  const YAML::Node segs = root["segments"];
  if (!segs || !segs.IsSequence()) throw std::runtime_error(file + ": key 'segments' must be a list");
  if (segs.size() != c.path.targets.size()) {
    throw std::runtime_error(file + ": " + std::to_string(segs.size()) + " segments for " +
                             std::to_string(c.path.targets.size()) + " waypoints");
  }
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const std::string key = "segments[" + std::to_string(i) + "]";
    const YAML::Node s = segs[i];
    if (!s["waypoint"] || !s["cpg_params"]) throw std::runtime_error(file + ": " + key + " needs waypoint and cpg_params");
    SegmentController sc;
    sc.waypoint = Eigen::Vector2d(s["waypoint"][0].as<double>(), s["waypoint"][1].as<double>());
    if ((sc.waypoint - c.path.targets[i]).norm() > 1e-9) {
      throw std::runtime_error(file + ": " + key + ".waypoint is not the path's waypoint " + std::to_string(i));
    }
    sc.cpg_params_file = (fs::path(dir) / s["cpg_params"].as<std::string>()).string();
    sc.params = loadCpgParams(sc.cpg_params_file);
    const std::string policy = s["policy"] ? s["policy"].as<std::string>() : "";
    if (!policy.empty()) {
      sc.policy_file = (fs::path(dir) / policy).string();
      if (!fs::exists(sc.policy_file)) throw std::runtime_error(file + ": " + key + ".policy '" + sc.policy_file + "' is missing");
    }
    c.segments.push_back(sc);
  }
  return c;
}

void writePathController(const std::string& dir, const TaskSpec& path, const std::vector<SegmentController>& segments) {
  writeFileAtomically((fs::path(dir) / "path.yaml").string(), taskSpecToYaml(path));
  std::ostringstream o;
  o << std::setprecision(17);
  o << "# A path controller: one segment controller per waypoint (docs/formats.md).\n"
    << "format: 1\npath: path.yaml\nsegments:\n";
  const fs::path base = fs::absolute(dir);
  for (const SegmentController& s : segments) {
    o << "  - waypoint: [" << s.waypoint.x() << ", " << s.waypoint.y() << "]\n"
      << "    cpg_params: " << fs::relative(s.cpg_params_file, base).string() << "\n"
      << "    policy: \"" << (s.policy_file.empty() ? "" : fs::relative(s.policy_file, base).string()) << "\"\n";
  }
  writeFileAtomically((fs::path(dir) / "segments.yaml").string(), o.str());
}

int nearestSegment(const PathController& c, const Eigen::Vector2d& target, double* distance) {
  std::vector<Eigen::Vector2d> w;
  for (const SegmentController& s : c.segments) w.push_back(s.waypoint);
  return nearestWaypoint(w, target, distance);
}

std::unique_ptr<Compensator> loadPolicyCompensator(const std::string& path) {
  const PolicyFileContents f = readPolicyFile(path);
  CompensatorConfig cc;
  cc.algorithm = f.algorithm;
  cc.observation = observationForDim(f.obs_dim);
  cc.obs_dim = f.obs_dim;
  cc.act_dim = kNumJoints;
  cc.hidden_sizes = f.hidden_sizes;
  cc.activation = f.activation;
  cc.mirror = f.mirror;
  cc.prior = f.prior;
  cc.action_scale = f.action_scale;
  std::unique_ptr<Compensator> p = makeCompensator(cc);
  p->load(path);
  return p;
}

}  // namespace asc_fish

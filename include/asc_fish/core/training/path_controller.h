#pragma once
// A path results folder's controller (docs/formats.md "Path results folder"): the path task
// (path.yaml) and one segment controller per waypoint (segments.yaml: the waypoint, the segment's
// CPG parameters and, when the segment's best controller uses it, its policy). PathTrainer writes
// it; cpg_global, sac_compensator, evaluate_paths and the tests read it with loadPathController.
#include <memory>
#include <string>
#include <vector>

#include "asc_fish/core/cpg/cpg_params.h"
#include "asc_fish/core/episode/task.h"
#include "asc_fish/core/learning/compensator.h"

namespace asc_fish {

struct SegmentController {
  Eigen::Vector2d waypoint = Eigen::Vector2d::Zero();
  CpgParams params;
  std::string cpg_params_file;  // absolute
  std::string policy_file;      // absolute; empty: the CPG alone
};

struct PathController {
  TaskSpec path;
  std::vector<SegmentController> segments;  // one per waypoint, in order
};

// A segment's controller from a train_asc results folder: cpg_params.yaml and, when summary.json
// says final_uses_compensator true (readFinalUsesCompensator), policy.bin. Throws
// std::runtime_error naming a missing file.
SegmentController segmentControllerFromResults(const std::string& dir, const Eigen::Vector2d& waypoint);

// Reads dir/segments.yaml and the path it names. Throws std::runtime_error naming the file and key
// (a missing file, a waypoint that is not the path's, a segment count that is not the waypoints').
PathController loadPathController(const std::string& dir);
// Writes dir/segments.yaml (atomically) for segments trained in dir/segment_<i>/ and dir/path.yaml.
void writePathController(const std::string& dir, const TaskSpec& path, const std::vector<SegmentController>& segments);

// The segment whose waypoint is nearest to `target`, and that distance (m): the nodes follow the
// waypoint in force on fish/target with it.
int nearestSegment(const PathController& c, const Eigen::Vector2d& target, double* distance = nullptr);

// A policy file as a compensator (the file names its algorithm, sizes and action scale).
std::unique_ptr<Compensator> loadPolicyCompensator(const std::string& path);

}  // namespace asc_fish

#pragma once
// ServoParamReader: reads a node's private parameters with their checks, collecting each bad one as
// "~name = value: why" (core ParamErrors), so a node refuses once with a message naming every bad
// parameter and its value. Reading goes on after a failure (returning the default) so one call site
// per parameter suffices; the node checks ok() once at the end.
#include <ros/node_handle.h>

#include <set>
#include <string>
#include <vector>

#include "asc_fish/core/sim/fish_types.h"
#include "asc_fish/core/servo/rate_limiter.h"
#include "asc_fish/core/util/param_errors.h"

namespace asc_fish {

class ServoParamReader {
 public:
  explicit ServoParamReader(const ros::NodeHandle& pnh) : pnh_(pnh) {}

  // A number in [lo, hi] (or (lo, hi] when lo_open).
  double number(const std::string& name, double def, double lo, double hi, bool lo_open = false);
  int integer(const std::string& name, int def, int lo, int hi);
  bool flag(const std::string& name, bool def);
  // A string, one of `allowed` when that is not empty; a required one has no default.
  std::string text(const std::string& name, const std::string& def,
                   const std::set<std::string>& allowed = {});
  // A list of kNumJoints numbers, each in [lo, hi].
  JointVector joints(const std::string& name, const JointVector& def, double lo, double hi);
  std::vector<int> integers(const std::string& name, const std::vector<int>& def, int lo, int hi);

  // Records a problem found later (e.g. by a core validate()) against a parameter.
  void fail(const std::string& message);
  bool ok() const { return errors_.empty(); }
  std::string error() const { return errors_.message(); }

 private:
  std::string describe(const std::string& name) const;  // "~name = <value as set>"
  void fail(const std::string& name, const std::string& why);
  // True, with the problem recorded, when an int (list) parameter was given as a double.
  bool refusedAsDouble(const std::string& name, bool list);

  ros::NodeHandle pnh_;
  ParamErrors errors_;
};

// lower_limits, upper_limits (rad, within +-kJointLimit), max_speed (rad/s), max_dt (s): the guard
// both servo nodes apply. Problems are recorded in the reader.
JointLimits readJointLimits(ServoParamReader& reader);

}  // namespace asc_fish

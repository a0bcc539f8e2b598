#include "asc_fish/core/joint_command.h"

#include <cmath>
#include <sstream>

namespace asc_fish {

CommandCheck parseJointCommand(const std::vector<std::string>& names, const std::vector<double>& values,
                               JointVector* out) {
  if (names.size() != static_cast<size_t>(kNumJoints) || values.size() != names.size()) {
    std::ostringstream msg;
    msg << "expected " << kNumJoints << " names and " << kNumJoints << " values, got " << names.size()
        << " names and " << values.size() << " values";
    return {CommandFault::kWrongLength, msg.str()};
  }
  JointVector parsed;
  std::array<bool, kNumJoints> seen{};
  for (size_t k = 0; k < names.size(); ++k) {
    int index = -1;
    for (int i = 0; i < kNumJoints; ++i) {
      if (names[k] == jointNames()[i]) index = i;
    }
    if (index < 0) return {CommandFault::kUnknownJoint, "unknown joint name '" + names[k] + "'"};
    if (seen[index]) return {CommandFault::kDuplicateJoint, "joint '" + names[k] + "' given twice"};
    if (!std::isfinite(values[k])) {
      std::ostringstream msg;
      msg << "value for " << names[k] << " is not finite (" << values[k] << ")";
      return {CommandFault::kNotFinite, msg.str()};
    }
    seen[index] = true;
    parsed[index] = values[k];
  }
  *out = parsed;
  return {};
}

const char* toString(CommandFault fault) {
  switch (fault) {
    case CommandFault::kNone: return "ok";
    case CommandFault::kWrongLength: return "wrong_length";
    case CommandFault::kUnknownJoint: return "unknown_joint";
    case CommandFault::kDuplicateJoint: return "duplicate_joint";
    case CommandFault::kNotFinite: return "not_finite";
  }
  return "unknown";
}

}  // namespace asc_fish

#pragma once
// Checking a joint command that arrives as (names, values), as every command message does.
// Any order of joint1..joint4 is accepted; each joint exactly once; every value finite.
#include <string>
#include <vector>

#include "asc_fish/core/fish_types.h"

namespace asc_fish {

enum class CommandFault { kNone, kWrongLength, kUnknownJoint, kDuplicateJoint, kNotFinite };

struct CommandCheck {
  CommandFault fault = CommandFault::kNone;
  std::string message;  // empty when fault == kNone
  bool ok() const { return fault == CommandFault::kNone; }
};

// On success writes the values in joint order (joint1..joint4) to *out; on failure leaves it untouched.
CommandCheck parseJointCommand(const std::vector<std::string>& names, const std::vector<double>& values,
                               JointVector* out);

const char* toString(CommandFault fault);

}  // namespace asc_fish

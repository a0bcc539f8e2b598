#pragma once
// Turns a (names, positions, stamp) triple, as it comes in a JointCommand message, into a JointVector
// in joint1..joint4 order, or says why it cannot: the one place where malformed commands are refused.
#include <optional>
#include <string>
#include <vector>

#include "asc_fish/core/sim/fish_types.h"

namespace asc_fish {

enum class RejectReason {
  kSizeMismatch,  // names and positions differ in length
  kWrongLength,   // not exactly kNumJoints entries
  kUnknownName,   // a name that is not joint1..joint4
  kDuplicateName,
  kNonFinite,     // NaN or infinite position
  kBadStamp,      // NaN, infinite or negative stamp
};
constexpr int kNumRejectReasons = 6;
// snake_case name, used as a diagnostics key ("size_mismatch", ...).
const char* rejectReasonName(RejectReason reason);

// Any order of names is accepted; each of joint1..joint4 exactly once.
std::optional<RejectReason> parseJointCommand(const std::vector<std::string>& names,
                                              const std::vector<double>& positions, double stamp,
                                              JointVector* out);

}  // namespace asc_fish

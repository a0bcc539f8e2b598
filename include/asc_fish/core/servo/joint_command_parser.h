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
  // The stamp rule of ServoMux's clocked submit (servo_mux.h), never returned by parseJointCommand:
  kStampAhead,    // stamped more than max_stamp_lead ahead of the mux's clock
  kStampBehind,   // stamped more than max_stamp_lag behind the mux's clock
  kOutOfOrder,    // stamped before the command held from the same source
};
constexpr int kNumRejectReasons = 9;
// snake_case name, used as a diagnostics key ("size_mismatch", ...).
const char* rejectReasonName(RejectReason reason);
// True for the reasons about the stamp (bad_stamp, stamp_ahead, stamp_behind, out_of_order): such a
// command says nothing about when a tick is, while one refused for its payload still has a usable stamp.
bool isStampReject(RejectReason reason);

// Any order of names is accepted; each of joint1..joint4 exactly once.
std::optional<RejectReason> parseJointCommand(const std::vector<std::string>& names,
                                              const std::vector<double>& positions, double stamp,
                                              JointVector* out);

}  // namespace asc_fish

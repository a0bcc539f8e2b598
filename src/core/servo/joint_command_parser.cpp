#include "asc_fish/core/servo/joint_command_parser.h"

#include <cmath>

namespace asc_fish {

const char* rejectReasonName(RejectReason reason) {
  switch (reason) {
    case RejectReason::kSizeMismatch: return "size_mismatch";
    case RejectReason::kWrongLength: return "wrong_length";
    case RejectReason::kUnknownName: return "unknown_name";
    case RejectReason::kDuplicateName: return "duplicate_name";
    case RejectReason::kNonFinite: return "non_finite";
    case RejectReason::kBadStamp: return "bad_stamp";
    case RejectReason::kStampAhead: return "stamp_ahead";
    case RejectReason::kStampBehind: return "stamp_behind";
    case RejectReason::kOutOfOrder: return "out_of_order";
  }
  return "unknown";
}

bool isStampReject(RejectReason reason) {
  return reason == RejectReason::kBadStamp || reason == RejectReason::kStampAhead ||
         reason == RejectReason::kStampBehind || reason == RejectReason::kOutOfOrder;
}

std::optional<RejectReason> parseJointCommand(const std::vector<std::string>& names,
                                              const std::vector<double>& positions, double stamp,
                                              JointVector* out) {
  if (!std::isfinite(stamp) || stamp < 0.0) return RejectReason::kBadStamp;
  if (names.size() != positions.size()) return RejectReason::kSizeMismatch;
  if (names.size() != static_cast<size_t>(kNumJoints)) return RejectReason::kWrongLength;
  JointVector q = JointVector::Zero();
  std::array<bool, kNumJoints> seen{};
  for (size_t i = 0; i < names.size(); ++i) {
    int index = -1;
    for (int j = 0; j < kNumJoints; ++j) {
      if (names[i] == jointNames()[j]) index = j;
    }
    if (index < 0) return RejectReason::kUnknownName;
    if (seen[index]) return RejectReason::kDuplicateName;
    seen[index] = true;
    if (!std::isfinite(positions[i])) return RejectReason::kNonFinite;
    q[index] = positions[i];
  }
  *out = q;
  return std::nullopt;
}

}  // namespace asc_fish

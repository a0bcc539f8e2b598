#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "asc_fish/core/servo/joint_command_parser.h"

using namespace asc_fish;

TEST(JointCommandParser, AcceptsAnyOrderAndReordersToJointOrder) {
  JointVector out = JointVector::Constant(9.0);
  const auto fault = parseJointCommand({"joint3", "joint1", "joint4", "joint2"}, {0.3, 0.1, 0.4, 0.2}, 1.0, &out);
  ASSERT_FALSE(fault) << rejectReasonName(*fault);
  EXPECT_DOUBLE_EQ(out[0], 0.1);
  EXPECT_DOUBLE_EQ(out[1], 0.2);
  EXPECT_DOUBLE_EQ(out[2], 0.3);
  EXPECT_DOUBLE_EQ(out[3], 0.4);
}

TEST(JointCommandParser, RefusesBadCommandsAndLeavesOutputUntouched) {
  const JointVector before = JointVector::Constant(9.0);
  JointVector out = before;
  const std::vector<std::string> names{"joint1", "joint2", "joint3", "joint4"};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(parseJointCommand(names, {0.1, 0.2, 0.3}, 1.0, &out), RejectReason::kSizeMismatch);
  EXPECT_EQ(parseJointCommand({"joint1", "joint2", "joint3"}, {0.1, 0.2, 0.3}, 1.0, &out), RejectReason::kWrongLength);
  EXPECT_EQ(parseJointCommand(names, {0.1, nan, 0.3, 0.4}, 1.0, &out), RejectReason::kNonFinite);
  EXPECT_EQ(parseJointCommand(names, {0.1, 0.2, -inf, 0.4}, 1.0, &out), RejectReason::kNonFinite);
  EXPECT_EQ(parseJointCommand({"joint1", "joint2", "tail", "joint4"}, {0, 0, 0, 0}, 1.0, &out),
            RejectReason::kUnknownName);
  EXPECT_EQ(parseJointCommand({"joint1", "joint1", "joint3", "joint4"}, {0, 0, 0, 0}, 1.0, &out),
            RejectReason::kDuplicateName);
  EXPECT_EQ(parseJointCommand(names, {0, 0, 0, 0}, nan, &out), RejectReason::kBadStamp);
  EXPECT_EQ(parseJointCommand(names, {0, 0, 0, 0}, -1.0, &out), RejectReason::kBadStamp);
  EXPECT_EQ(out, before);
}

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "asc_fish/core/joint_command.h"

using namespace asc_fish;

TEST(JointCommand, AcceptsAnyOrderAndReordersToJointOrder) {
  JointVector out = JointVector::Constant(9.0);
  const CommandCheck c = parseJointCommand({"joint3", "joint1", "joint4", "joint2"}, {0.3, 0.1, 0.4, 0.2}, &out);
  ASSERT_TRUE(c.ok()) << c.message;
  EXPECT_DOUBLE_EQ(out[0], 0.1);
  EXPECT_DOUBLE_EQ(out[1], 0.2);
  EXPECT_DOUBLE_EQ(out[2], 0.3);
  EXPECT_DOUBLE_EQ(out[3], 0.4);
}

TEST(JointCommand, RefusesBadCommandsAndLeavesOutputUntouched) {
  const JointVector before = JointVector::Constant(9.0);
  JointVector out = before;
  const std::vector<std::string> names{"joint1", "joint2", "joint3", "joint4"};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(parseJointCommand(names, {0.1, 0.2, 0.3}, &out).fault, CommandFault::kWrongLength);
  EXPECT_EQ(parseJointCommand({"joint1", "joint2", "joint3"}, {0.1, 0.2, 0.3}, &out).fault,
            CommandFault::kWrongLength);
  EXPECT_EQ(parseJointCommand(names, {0.1, nan, 0.3, 0.4}, &out).fault, CommandFault::kNotFinite);
  EXPECT_EQ(parseJointCommand(names, {0.1, 0.2, -inf, 0.4}, &out).fault, CommandFault::kNotFinite);
  const CommandCheck unknown = parseJointCommand({"joint1", "joint2", "tail", "joint4"}, {0, 0, 0, 0}, &out);
  EXPECT_EQ(unknown.fault, CommandFault::kUnknownJoint);
  EXPECT_NE(unknown.message.find("tail"), std::string::npos);
  EXPECT_EQ(parseJointCommand({"joint1", "joint1", "joint3", "joint4"}, {0, 0, 0, 0}, &out).fault,
            CommandFault::kDuplicateJoint);
  EXPECT_EQ(out, before);
}

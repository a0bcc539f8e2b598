#include "asc_fish/core/sim/trajectory_io.h"

#include <gtest/gtest.h>

#include <string>

using asc_fish::parseTrajectoryCsv;
using asc_fish::TrajectoryError;

namespace {

std::string header() { return std::string(asc_fish::trajectoryColumns()) + "\n"; }
const char* kRow0 = "0,0,0,0,0.1,0.2,0.3,0.4,1,2,3,4,0.5,0.6,0.7,0.8,0,0.11,0.12,0.13,0.14\n";
const char* kRow1 = "0.02,0.004,-0.001,0.01,0.1,0.2,0.3,0.4,1,2,3,4,0.5,0.6,0.7,0.8,0.25,0.11,0.12,0.13,0.14\n";

void expectRefused(const std::string& text, const std::string& needle) {
  try {
    parseTrajectoryCsv(text, "traj.csv");
    FAIL() << "accepted: " << text;
  } catch (const TrajectoryError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(TrajectoryIo, ReadsEveryColumnInPlace) {
  const auto s = parseTrajectoryCsv(header() + kRow0 + kRow1, "traj.csv");
  ASSERT_EQ(s.size(), 2u);
  EXPECT_DOUBLE_EQ(s[1].t, 0.02);
  EXPECT_DOUBLE_EQ(s[1].pose.x, 0.004);
  EXPECT_DOUBLE_EQ(s[1].pose.y, -0.001);
  EXPECT_DOUBLE_EQ(s[1].pose.yaw, 0.01);
  EXPECT_DOUBLE_EQ(s[1].q(3), 0.4);
  EXPECT_DOUBLE_EQ(s[1].dq(0), 1.0);
  EXPECT_DOUBLE_EQ(s[1].tau(2), 0.7);
  EXPECT_DOUBLE_EQ(s[1].energy, 0.25);
  EXPECT_DOUBLE_EQ(s[1].command(3), 0.14);
}

TEST(TrajectoryIo, RefusesBadInputNamingTheLine) {
  expectRefused("t,x,y\n0,0,0\n", "traj.csv:1: header");
  expectRefused(header(), "no rows");
  expectRefused(header() + kRow0 + "0.02,1,2\n", "traj.csv:3: 3 fields");
  expectRefused(header() + std::string(kRow1) + kRow0, "traj.csv:3: time goes backwards");
  std::string nan_row = kRow1;
  nan_row.replace(nan_row.find("0.004"), 5, "nan");
  expectRefused(header() + kRow0 + nan_row, "traj.csv:3: field 2 is not finite");
  std::string word_row = kRow1;
  word_row.replace(word_row.find("0.004"), 5, "abc");
  expectRefused(header() + kRow0 + word_row, "'abc' is not a number");
  expectRefused(header() + std::string(kRow0).insert(std::string(kRow0).size() - 1, ",9"), "more than 21 fields");
}

TEST(TrajectoryIo, MissingFileIsNamed) {
  try {
    asc_fish::readTrajectoryCsv("/nonexistent/trajectory.csv");
    FAIL();
  } catch (const TrajectoryError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/trajectory.csv"), std::string::npos);
  }
}

TEST(TrajectoryIo, SampleIndexAtPicksTheLastSampleAtOrBefore) {
  const auto s = parseTrajectoryCsv(header() + kRow0 + kRow1, "traj.csv");
  EXPECT_EQ(asc_fish::sampleIndexAt(s, -1.0), 0u);
  EXPECT_EQ(asc_fish::sampleIndexAt(s, 0.0), 0u);
  EXPECT_EQ(asc_fish::sampleIndexAt(s, 0.019), 0u);
  EXPECT_EQ(asc_fish::sampleIndexAt(s, 0.02), 1u);
  EXPECT_EQ(asc_fish::sampleIndexAt(s, 5.0), 1u);
}

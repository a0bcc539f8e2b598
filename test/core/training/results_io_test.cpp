// results_io's summary.json readers: what evaluate_robustness and a path's segments read of a
// results folder.
#include "asc_fish/core/training/results_io.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>

#include "support/test_files.h"

using namespace asc_fish;
namespace fs = std::filesystem;

namespace {

std::string folderWithSummary(const std::string& name, const std::string& summary) {
  const std::string dir = freshTestDir("results_io_" + name);
  fs::create_directories(dir);
  std::ofstream(dir + "/summary.json") << summary;
  return dir;
}

std::string refusal(const std::string& dir) {
  try {
    readFinalUsesCompensator(dir);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// The two number writers of the results: summary.json names a non-finite value, the path and
// family summaries write null; finite values the same 10 digits in both.
TEST(ResultsIo, NumbersAreWrittenWithTenDigitsAndNonFiniteOnesNamedOrNull) {
  EXPECT_EQ(jsonNumber(1.0 / 3.0), "0.3333333333");
  EXPECT_EQ(jsonNumberOrNull(1.0 / 3.0), "0.3333333333");
  EXPECT_EQ(jsonNumber(std::numeric_limits<double>::infinity()), "Infinity");
  EXPECT_EQ(jsonNumberOrNull(std::numeric_limits<double>::infinity()), "null");
  EXPECT_EQ(jsonNumberOrNull(std::nan("")), "null");
}

TEST(ResultsIo, FinalUsesCompensatorIsReadFromTheTrainersSummary) {
  // The layout the trainer writes (metrics objects before the key, names after it).
  const std::string head = "{\n  \"task\": \"task1\",\n  \"final\": {\"speed_mps\": 0.1, \"energy_per_m\": null,"
                           " \"deviation_pct\": Infinity},\n  \"final_uses_compensator\": ";
  const std::string tail = ",\n  \"phases\": [\"es0\", \"sac1\"],\n  \"seed\": 1\n}\n";
  EXPECT_TRUE(readFinalUsesCompensator(folderWithSummary("true", head + "true" + tail)));
  EXPECT_FALSE(readFinalUsesCompensator(folderWithSummary("false", head + "false" + tail)));
  // Any JSON spacing (a summary written by another tool, or edited).
  EXPECT_FALSE(readFinalUsesCompensator(folderWithSummary("compact", "{\"final_uses_compensator\":false}")));
  EXPECT_EQ(readSummaryJson(folderWithSummary("numbers", "{\"wall_clock_s\": 12.5}"))["wall_clock_s"].as<double>(),
            12.5);
}

TEST(ResultsIo, AFolderWithoutASummaryIsRefusedNamingIt) {
  const std::string dir = freshTestDir("results_io_none");
  fs::create_directories(dir);
  const std::string why = refusal(dir);
  EXPECT_NE(why.find("'" + dir + "'"), std::string::npos) << why;
  EXPECT_NE(why.find("no summary.json"), std::string::npos) << why;
  EXPECT_THROW(readSummaryJson(dir), std::runtime_error);
}

TEST(ResultsIo, AMissingOrMalformedKeyIsRefusedNamingIt) {
  for (const char* bad : {"{\"final\": {}}", "{\"final_uses_compensator\": \"maybe\"}",
                          "{\"final_uses_compensator\": [true]}"}) {
    const std::string why = refusal(folderWithSummary("bad", bad));
    EXPECT_NE(why.find("final_uses_compensator"), std::string::npos) << bad << ": " << why;
    EXPECT_NE(why.find("summary.json"), std::string::npos) << bad << ": " << why;
  }
  const std::string why = refusal(folderWithSummary("unparsable", "{\"final_uses_compensator\": tr"));
  EXPECT_NE(why.find("summary.json"), std::string::npos) << why;
}

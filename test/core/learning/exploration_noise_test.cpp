// Exploring noise correlated in time (CompensatorConfig::exploration_correlation): a fresh draw every
// tick dithers the servos at 50 Hz, so the noise may instead follow rho * the last + sqrt(1 - rho^2)
// * a fresh draw. The spread of an exploring action must stay the policy's, the deployed mean must not
// move, a learner file must carry the noise on so a resumed learner explores as the saved one would,
// files written before it existed must still load, and a learner handed on through a file learns
// with its own config (what the trainer gives sac_compensator).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "asc_fish/core/learning/compensator.h"
#include "asc_fish/core/learning/learner_config.h"
#include "asc_fish/core/util/binary_io.h"
#include "support/learner_fixture.h"

namespace asc_fish {
namespace {

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / (name + "_" + std::to_string(getpid()) + ".bin")).string();
}

std::string readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void writeBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

struct NoiseStats {
  double spread = 0.0;  // rms of the exploring action about the mean, first joint
  double lag1 = 0.0;    // correlation of successive deviations
};

// n exploring actions for one observation, as deviations from the deployed mean.
NoiseStats exploringStats(Compensator& c, int n) {
  const Eigen::VectorXd o = Eigen::Vector3d(0.4, -0.3, 0.2);
  const double mean = c.act(o, true)[0];
  std::vector<double> d(static_cast<std::size_t>(n));
  for (auto& v : d) v = c.act(o, false)[0] - mean;
  double sq = 0.0, cross = 0.0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    sq += d[i] * d[i];
    if (i > 0) cross += d[i] * d[i - 1];
  }
  return {std::sqrt(sq / n), cross / sq};
}

CompensatorConfig sacConfig(double rho) {
  CompensatorConfig c = smallLearnerConfig("sac");
  c.initial_log_std = -2.0;  // small enough that tanh is nearly linear over the spread
  c.exploration_correlation = rho;
  return c;
}

TEST(ExplorationNoise, SacNoiseIsCorrelatedAsAskedWithTheSameSpreadAndMean) {
  const auto fresh = makeCompensator(sacConfig(0.0));
  const auto slow = makeCompensator(sacConfig(0.97));
  const Eigen::VectorXd o = Eigen::Vector3d(0.4, -0.3, 0.2);
  EXPECT_EQ(fresh->act(o, true), slow->act(o, true)) << "the deployed mean moved";
  const NoiseStats a = exploringStats(*fresh, 40000);
  const NoiseStats b = exploringStats(*slow, 40000);
  EXPECT_NEAR(a.lag1, 0.0, 0.03);
  EXPECT_NEAR(b.lag1, 0.97, 0.01);
  // About 600 independent samples at rho 0.97: the spread to some 3 %.
  EXPECT_NEAR(b.spread / a.spread, 1.0, 0.12) << a.spread << " / " << b.spread;
  EXPECT_GT(a.spread, 0.0);
}

TEST(ExplorationNoise, DdpgNoiseIsCorrelatedAsAsked) {
  CompensatorConfig c = smallLearnerConfig("ddpg");
  c.exploration_correlation = 0.9;
  const auto slow = makeCompensator(c);
  c.exploration_correlation = 0.0;
  const auto fresh = makeCompensator(c);
  const NoiseStats a = exploringStats(*fresh, 20000);
  const NoiseStats b = exploringStats(*slow, 20000);
  EXPECT_NEAR(a.lag1, 0.0, 0.03);
  EXPECT_NEAR(b.lag1, 0.9, 0.02);
  EXPECT_NEAR(b.spread / a.spread, 1.0, 0.1);
}

TEST(ExplorationNoise, RefusesACorrelationOutsideZeroToOneNamingIt) {
  for (double bad : {1.0, -0.1, 1.5, std::nan(""), std::numeric_limits<double>::infinity()}) {
    try {
      makeCompensator(sacConfig(bad));
      FAIL() << "exploration_correlation = " << bad << " was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), testing::HasSubstr("exploration_correlation"));
      EXPECT_THAT(e.what(), testing::HasSubstr("in [0, 1)"));
    }
  }
}

// The noise's last value is in the learner file: a learner loaded from it explores on exactly as the
// one that saved it, not from a fresh draw.
TEST(ExplorationNoise, ALoadedLearnerGoesOnWithTheSavedNoise) {
  const CompensatorConfig c = sacConfig(0.97);
  const auto writer = makeCompensator(c);
  const Eigen::VectorXd o = Eigen::Vector3d(0.1, 0.2, -0.1);
  for (int k = 0; k < 50; ++k) writer->act(o, false);
  const std::string path = tempPath("noise_learner");
  writer->saveLearner(path);
  const auto reader = makeCompensator(c);
  reader->loadLearner(path);
  for (int k = 0; k < 20; ++k) EXPECT_EQ(reader->act(o, false), writer->act(o, false)) << "step " << k;
  const std::optional<CompensatorConfig> back = readLearnerConfig(path);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->exploration_correlation, 0.97);
  std::remove(path.c_str());
}

// A version 2 file (written before the noise was correlated: no correlation in its config, no noise
// state after its counters) still loads, as an uncorrelated learner's. Made from a version 3 file by
// taking out what version 3 added and checksumming it again.
TEST(ExplorationNoise, AVersion2LearnerFileStillLoads) {
  const CompensatorConfig c = sacConfig(0.0);
  const auto writer = makeCompensator(c);
  const std::string path = tempPath("v2_learner");
  writer->saveLearner(path);
  std::string bytes = readBytes(path);
  BinaryWriter config_block;
  putCompensatorConfig(config_block, c);
  const std::size_t at = bytes.find(config_block.bytes());
  ASSERT_NE(at, std::string::npos);
  const std::size_t correlation_at = at + config_block.bytes().size() - sizeof(double);
  const std::size_t hash_at = bytes.size() - sizeof(std::uint64_t);
  // Before the checksum: the noise state, an empty array (its uint64 count, 0).
  std::string body = bytes.substr(0, hash_at - sizeof(std::uint64_t));
  body.erase(correlation_at, sizeof(double));
  const std::uint32_t v2 = 2;
  std::memcpy(&body[8], &v2, sizeof(v2));
  BinaryWriter w;
  w.putBytes(body);
  writeBytes(path, w.finish());

  const std::optional<CompensatorConfig> back = readLearnerConfig(path);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->exploration_correlation, 0.0);
  EXPECT_EQ(compensatorConfigDifference(*back, c), "");
  const auto reader = makeCompensator(c);
  reader->loadLearner(path);
  const Eigen::VectorXd o = Eigen::Vector3d(0.3, 0.3, 0.3);
  EXPECT_EQ(reader->act(o, true), writer->act(o, true));
  for (int k = 0; k < 5; ++k) EXPECT_EQ(reader->act(o, false), writer->act(o, false)) << "step " << k;
  std::remove(path.c_str());
}

// A fine-tune starts from a learner trained with another schedule; in process its learner keeps the
// fine-tune's config and takes the file's state, and the file handed to the graph's node (which adopts
// a file's config) must make it learn the same.
TEST(ExplorationNoise, AFileHandedOnCarriesTheLearnersOwnConfigAndTheFilesState) {
  const CompensatorConfig trained = sacConfig(0.0);
  const auto start = makeCompensator(trained);
  const Eigen::VectorXd o = Eigen::Vector3d(-0.2, 0.1, 0.5);
  for (int k = 0; k < 30; ++k) start->observe(o, start->act(o, false), 0.1, o, false);
  for (int k = 0; k < 5; ++k) start->update();
  const std::string path = tempPath("start_learner"), to = tempPath("handed_learner");
  start->saveLearner(path);

  EXPECT_EQ(learnerFileInConfig(path, trained, to), path) << "a file already in the config is handed as it is";
  EXPECT_FALSE(std::filesystem::exists(to));

  const CompensatorConfig own = sacConfig(0.97);
  ASSERT_EQ(learnerFileInConfig(path, own, to), to);
  const std::optional<CompensatorConfig> handed = readLearnerConfig(to);
  ASSERT_TRUE(handed.has_value());
  EXPECT_EQ(compensatorConfigDifference(*handed, own), "");
  // What the node builds from the handed file acts as the learner in process does.
  const auto in_process = makeCompensator(own);
  in_process->loadLearner(path);
  const auto node = makeCompensator(adoptedLearnerConfig(sacConfig(0.0), handed, false, to));
  node->loadLearner(to);
  EXPECT_EQ(node->bufferSize(), 30);
  EXPECT_EQ(node->updates(), in_process->updates());
  for (int k = 0; k < 10; ++k) EXPECT_EQ(node->act(o, false), in_process->act(o, false)) << "step " << k;
  std::remove(path.c_str());
  std::remove(to.c_str());
}

}  // namespace
}  // namespace asc_fish

// The versioned policy file: round trip for both algorithms, and refusal (with a message that
// says why, leaving the compensator unchanged) of wrong versions, sizes, algorithms, scales,
// truncated and corrupted files.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>

#include "asc_fish/core/learning/compensator.h"
#include "asc_fish/core/learning/compensator_observation.h"
#include "asc_fish/core/util/random.h"

namespace asc_fish {
namespace {

using testing::HasSubstr;

CompensatorConfig fishConfig(const std::string& algorithm) {
  CompensatorConfig c;
  c.algorithm = algorithm;
  c.obs_dim = kCompensatorObsDim;
  c.act_dim = kNumJoints;
  c.update_after = 0;
  c.batch_size = 16;
  return c;
}

std::string tempPath(const std::string& name) {
  return testing::TempDir() + "asc_fish_policy_" + name + ".bin";
}

std::string readBytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

void writeBytes(const std::string& path, const std::string& bytes) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

Eigen::VectorXd probe() { return Eigen::VectorXd::LinSpaced(kCompensatorObsDim, -1.0, 1.0); }

// Trains a little so the saved policy differs from a fresh one of the same seed.
void trainABit(Compensator& c) {
  Rng rng(3);
  for (int i = 0; i < 64; ++i) {
    Eigen::VectorXd o(kCompensatorObsDim), o2(kCompensatorObsDim);
    for (int k = 0; k < kCompensatorObsDim; ++k) {
      o[k] = rng.normal();
      o2[k] = rng.normal();
    }
    c.observe(o, c.act(o, false), o[0], o2, false);
    c.update();
  }
}

void expectRefused(Compensator& c, const std::string& path, const std::string& why) {
  const Eigen::VectorXd before = c.act(probe(), true);
  try {
    c.load(path);
    FAIL() << "accepted " << path << " (expected: " << why << ")";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr(why));
    EXPECT_THAT(e.what(), HasSubstr(path));
  }
  EXPECT_EQ(c.act(probe(), true), before) << "a refused load changed the policy";
}

class PolicyFileTest : public testing::TestWithParam<std::string> {};

TEST_P(PolicyFileTest, RoundTripRestoresTheDeployedPolicy) {
  auto trained = makeCompensator(fishConfig(GetParam()));
  trainABit(*trained);
  const std::string path = tempPath(GetParam() + "_roundtrip");
  trained->save(path);
  CompensatorConfig other = fishConfig(GetParam());
  other.seed = 77;  // different initial weights
  auto loaded = makeCompensator(other);
  EXPECT_NE(loaded->act(probe(), true), trained->act(probe(), true));
  loaded->load(path);
  // Stored as float64, the float networks come back bit for bit.
  EXPECT_EQ(loaded->act(probe(), true), trained->act(probe(), true));
  std::remove(path.c_str());
}

TEST_P(PolicyFileTest, RefusesOtherSizesAlgorithmAndScale) {
  auto c = makeCompensator(fishConfig(GetParam()));
  const std::string path = tempPath(GetParam() + "_sizes");

  CompensatorConfig wider = fishConfig(GetParam());
  wider.hidden_sizes = {64, 32};
  makeCompensator(wider)->save(path);
  expectRefused(*c, path, "hidden [64,32]");

  CompensatorConfig fewer = fishConfig(GetParam());
  fewer.obs_dim = 10;
  makeCompensator(fewer)->save(path);
  expectRefused(*c, path, "obs_dim 10");

  CompensatorConfig scale = fishConfig(GetParam());
  scale.action_scale = 0.03;
  makeCompensator(scale)->save(path);
  expectRefused(*c, path, "action scale 0.03");

  CompensatorConfig algo = fishConfig(GetParam() == "sac" ? "ddpg" : "sac");
  makeCompensator(algo)->save(path);
  expectRefused(*c, path, "policy; this compensator is " + GetParam());
  std::remove(path.c_str());
}

TEST_P(PolicyFileTest, RefusesWrongVersionTruncatedAndCorruptedFiles) {
  auto c = makeCompensator(fishConfig(GetParam()));
  const std::string good = tempPath(GetParam() + "_good");
  const std::string bad = tempPath(GetParam() + "_bad");
  makeCompensator(fishConfig(GetParam()))->save(good);
  const std::string bytes = readBytes(good);
  ASSERT_GT(bytes.size(), 100u);

  std::string v = bytes;
  v[8] = static_cast<char>(kPolicyFileVersion + 1);  // the version field follows the 8-byte magic
  writeBytes(bad, v);
  expectRefused(*c, bad, "format version " + std::to_string(kPolicyFileVersion + 1));

  std::string magic = bytes;
  magic[0] = 'X';
  writeBytes(bad, magic);
  expectRefused(*c, bad, "bad magic");

  for (std::size_t cut : {std::size_t{4}, std::size_t{20}, bytes.size() / 2, bytes.size() - 1}) {
    writeBytes(bad, bytes.substr(0, cut));
    expectRefused(*c, bad, "truncated");
  }

  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x10;  // inside the parameters
  writeBytes(bad, flipped);
  expectRefused(*c, bad, "checksum");

  writeBytes(bad, bytes + "x");
  expectRefused(*c, bad, "unexpected bytes");

  expectRefused(*c, tempPath("does_not_exist"), "cannot open");
  std::remove(good.c_str());
  std::remove(bad.c_str());
}

// The learner checkpoint: a learner loaded from it goes on exactly as the saved one does (same
// exploring actions, same updates), which a policy file alone does not give.
TEST_P(PolicyFileTest, LearnerRoundTripGoesOnExactlyAsTheSavedLearner) {
  auto a = makeCompensator(fishConfig(GetParam()));
  trainABit(*a);
  const std::string path = tempPath(GetParam() + "_learner");
  a->saveLearner(path);
  auto b = makeCompensator(fishConfig(GetParam()));
  b->loadLearner(path);
  EXPECT_EQ(b->bufferSize(), a->bufferSize());
  EXPECT_EQ(b->updates(), a->updates());
  auto policy_only = makeCompensator(fishConfig(GetParam()));
  const std::string policy = tempPath(GetParam() + "_policy_only");
  a->save(policy);
  policy_only->load(policy);
  trainABit(*a);
  trainABit(*b);
  trainABit(*policy_only);
  EXPECT_EQ(b->act(probe(), true), a->act(probe(), true));
  EXPECT_EQ(b->act(probe(), false), a->act(probe(), false)) << "the random streams differ";
  EXPECT_NE(policy_only->act(probe(), true), a->act(probe(), true))
      << "the policy file alone should not carry the learning state (the test would prove nothing)";
  std::remove(path.c_str());
  std::remove(policy.c_str());
}

TEST_P(PolicyFileTest, LearnerFileRefusesOtherFilesTruncationAndCorruption) {
  auto a = makeCompensator(fishConfig(GetParam()));
  trainABit(*a);
  const std::string good = tempPath(GetParam() + "_learner_good");
  const std::string bad = tempPath(GetParam() + "_learner_bad");
  a->saveLearner(good);
  const std::string bytes = readBytes(good);
  const auto expectLearnerRefused = [&](Compensator& c, const std::string& why) {
    const long buffer = c.bufferSize();
    const Eigen::VectorXd before = c.act(probe(), true);
    try {
      c.loadLearner(bad);
      FAIL() << "accepted a learner file that is " << why;
    } catch (const std::runtime_error& e) {
      EXPECT_THAT(e.what(), HasSubstr(why));
      EXPECT_THAT(e.what(), HasSubstr(bad));
    }
    EXPECT_EQ(c.act(probe(), true), before) << "a refused load changed the policy";
    EXPECT_EQ(c.bufferSize(), buffer) << "a refused load changed the replay buffer";
  };
  auto c = makeCompensator(fishConfig(GetParam()));
  a->save(bad);  // a policy file is not a learner file
  expectLearnerRefused(*c, "bad magic");
  for (std::size_t cut : {std::size_t{10}, bytes.size() / 3, bytes.size() - 9}) {
    writeBytes(bad, bytes.substr(0, cut));
    expectLearnerRefused(*c, "truncated");
  }
  // In the networks, in the state after them (the random stream near the end), in the update
  // counter (before the exploring noise's empty array and the checksum, 8 bytes each).
  for (std::size_t at : {bytes.size() / 2, bytes.size() - 3000, bytes.size() - 20}) {
    std::string flipped = bytes;
    flipped[at] ^= 0x10;
    writeBytes(bad, flipped);
    expectLearnerRefused(*c, "corrupted");
  }
  CompensatorConfig wider = fishConfig(GetParam());
  wider.hidden_sizes = {32, 16};
  auto other = makeCompensator(wider);
  writeBytes(bad, bytes);
  expectLearnerRefused(*other, "hidden");
  std::remove(good.c_str());
  std::remove(bad.c_str());
}

INSTANTIATE_TEST_SUITE_P(Algorithms, PolicyFileTest, testing::Values("sac", "ddpg"));

TEST(PolicyFile, SaveToAnUnwritablePathThrows) {
  auto c = makeCompensator(fishConfig("sac"));
  EXPECT_THROW(c->save("/nonexistent_dir_asc_fish/policy.bin"), std::runtime_error);
}

}  // namespace
}  // namespace asc_fish

namespace asc_fish {
namespace {

// A ReLU policy round-trips (as version 2, which names the activation), a tanh file stays version 1
// (what earlier builds wrote), and neither loads into a compensator of the other activation.
TEST_P(PolicyFileTest, TheActivationIsRecordedAndChecked) {
  CompensatorConfig relu = fishConfig(GetParam());
  relu.activation = "relu";
  auto trained = makeCompensator(relu);
  trainABit(*trained);
  const std::string path = tempPath(GetParam() + "_relu");
  trained->save(path);
  EXPECT_EQ(readBytes(path)[8], 2);
  auto loaded = makeCompensator(relu);
  loaded->load(path);
  EXPECT_TRUE(loaded->act(probe(), true).isApprox(trained->act(probe(), true), 1e-12));
  auto tanh_comp = makeCompensator(fishConfig(GetParam()));
  expectRefused(*tanh_comp, path, "holds relu networks");
  const std::string tanh_path = tempPath(GetParam() + "_tanh_v1");
  tanh_comp->save(tanh_path);
  EXPECT_EQ(readBytes(tanh_path)[8], 1);
  expectRefused(*loaded, tanh_path, "holds tanh networks");
  relu.activation = "sigmoid";
  EXPECT_THROW(makeCompensator(relu), std::invalid_argument);
  std::remove(path.c_str());
  std::remove(tanh_path.c_str());
}

}  // namespace
}  // namespace asc_fish

namespace asc_fish {
namespace {

// What the mirror and prior tests share: a trained policy of `with` (one of them set) is written
// in `version`, loads back into a compensator of `with` acting the same, and a plain compensator
// refuses it (`has`); a plain policy is version 1 and `with`'s refuses it (`has_none`). Returns the
// policy's path; the caller removes it.
std::string expectRecordedAndChecked(const CompensatorConfig& with, int version, const std::string& has,
                                     const std::string& has_none, const std::string& name) {
  auto trained = makeCompensator(with);
  trainABit(*trained);
  const std::string path = tempPath(name);
  trained->save(path);
  EXPECT_EQ(readBytes(path)[8], version);
  auto loaded = makeCompensator(with);
  loaded->load(path);
  EXPECT_TRUE(loaded->act(probe(), true).isApprox(trained->act(probe(), true), 1e-12));
  auto plain = makeCompensator(fishConfig("sac"));
  expectRefused(*plain, path, has);
  const std::string plain_path = tempPath(name + "_plain");
  plain->save(plain_path);
  EXPECT_EQ(readBytes(plain_path)[8], 1);
  expectRefused(*loaded, plain_path, has_none);
  std::remove(plain_path.c_str());
  return path;
}

// A mirrored actor's policy is version 3, holds its mirror, and loads only into a compensator with
// the same mirror: a plain policy would act differently on the same observation.
TEST(PolicyFile, TheMirrorIsRecordedAndChecked) {
  CompensatorConfig odd = fishConfig("sac");
  odd.mirror = std::vector<double>(static_cast<std::size_t>(odd.obs_dim), 1.0);
  odd.mirror[2] = -1.0;
  const std::string path = expectRecordedAndChecked(odd, 3, "has mirror [", "has no mirror", "sac_mirror");
  EXPECT_EQ(readPolicyFile(path).mirror, odd.mirror);
  std::remove(path.c_str());
}

// A policy with a prior is version 4, holds its prior (and its mirror), and loads only into a
// compensator with the same prior: the same network acts differently with another one.
TEST(PolicyFile, ThePriorIsRecordedAndChecked) {
  CompensatorConfig led = fishConfig("sac");
  led.prior = std::vector<double>(static_cast<std::size_t>(led.obs_dim), 0.0);
  led.prior[2] = -5.0;
  const std::string path = expectRecordedAndChecked(led, 4, "has prior [", "has no prior", "sac_prior");
  EXPECT_EQ(readPolicyFile(path).prior, led.prior);
  EXPECT_TRUE(readPolicyFile(path).mirror.empty());
  CompensatorConfig other = led;
  other.prior[2] = -4.0;
  auto different = makeCompensator(other);
  expectRefused(*different, path, "has prior [");
  std::remove(path.c_str());
}

}  // namespace
}  // namespace asc_fish

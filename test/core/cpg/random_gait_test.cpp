// randomCpgParams and initialGait: what the tools' --init values start training from.
#include "asc_fish/core/cpg/random_gait.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>
#include <string>

#include "support/test_files.h"

using namespace asc_fish;
namespace fs = std::filesystem;

TEST(RandomGait, IsWithinTheBoundsAndReproducibleFromItsSeed) {
  const CpgVector v = randomCpgParams(5).toVector();
  for (int i = 0; i < kNumCpgParams; ++i) {
    EXPECT_GE(v[i], CpgParams::lowerBounds()[i]) << i;
    EXPECT_LE(v[i], CpgParams::upperBounds()[i]) << i;
  }
  EXPECT_EQ(randomCpgParams(5), randomCpgParams(5));
  EXPECT_FALSE(randomCpgParams(5) == randomCpgParams(6));
}

TEST(InitialGait, HandIsTheHandGaitFile) {
  EXPECT_EQ(initialGait("hand", 9), loadCpgParams(handGaitPath()));
  EXPECT_TRUE(fs::exists(handGaitPath()));
}

TEST(InitialGait, RandomUsesTheTrainingSeedAndRandomNItsOwn) {
  EXPECT_EQ(initialGait("random", 7), randomCpgParams(7));
  EXPECT_EQ(initialGait("random:3", 7), randomCpgParams(3));
  EXPECT_EQ(initialGait("random:0", 7), randomCpgParams(0));
  EXPECT_FALSE(initialGait("random", 7) == initialGait("random:3", 7));
}

TEST(InitialGait, AnyOtherValueIsAParameterFile) {
  const std::string dir = freshTestDir("initial_gait_file");
  fs::create_directories(dir);
  const std::string file = dir + "/gait.yaml";
  saveCpgParams(file, randomCpgParams(11));
  EXPECT_EQ(initialGait(file, 7), randomCpgParams(11));
  try {
    initialGait(dir + "/missing.yaml", 7);
    FAIL() << "a missing file was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("missing.yaml"), std::string::npos) << e.what();
  }
}

TEST(InitialGait, AMalformedRandomSeedIsRefusedNamingIt) {
  for (const std::string bad : {"random:", "random:-1", "random:7x", "random:abc", "random:1.5",
                                "random:99999999999999999999"}) {
    try {
      initialGait(bad, 7);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("'" + bad + "'"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("random:N"), std::string::npos) << e.what();
    }
  }
}

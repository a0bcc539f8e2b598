// StampPairer: ticks paired by stamp whatever order their messages arrive in, handed on in stamp
// order; a tick whose missing message can no longer come (its topic sent a later stamp) or that
// overflows the window is skipped, saying what it had.
#include "asc_fish/core/episode/stamp_pairer.h"

#include <gtest/gtest.h>

#include <string>

using namespace asc_fish;

namespace {
using Pairer = StampPairer<std::string, int>;

std::vector<std::int64_t> stamps(const std::vector<Pairer::Tick>& ticks) {
  std::vector<std::int64_t> out;
  for (const auto& t : ticks) out.push_back(t.stamp);
  return out;
}
}  // namespace

TEST(StampPairer, PairsByStampInAnyArrivalOrderAndHandsOnInStampOrder) {
  Pairer p(true, 100);
  std::vector<Pairer::Tick> ready;
  std::vector<Pairer::Skipped> skipped;
  // Each topic in stamp order, the topics interleaved: odometry runs a tick ahead.
  p.addOdom(10, "o10");
  p.addOdom(20, "o20");
  p.addEnergy(10, 0.1);
  p.take(&ready, &skipped);
  EXPECT_TRUE(ready.empty()) << "tick 10 waits for its joints, tick 20 behind it";
  p.addJoints(10, 1);
  p.addJoints(20, 2);
  p.take(&ready, &skipped);
  EXPECT_EQ(stamps(ready), (std::vector<std::int64_t>{10})) << "tick 20 waits for its energy";
  p.addEnergy(20, 0.2);
  p.take(&ready, &skipped);
  ASSERT_EQ(stamps(ready), (std::vector<std::int64_t>{10, 20}));
  EXPECT_EQ(ready[0].odom, "o10");
  EXPECT_EQ(ready[0].joints, 1);
  EXPECT_DOUBLE_EQ(ready[1].energy, 0.2);
  EXPECT_TRUE(skipped.empty());
  EXPECT_EQ(p.waiting(), 0u);
}

TEST(StampPairer, WithoutEnergyATickIsCompleteWithOdometryAndJoints) {
  Pairer p(false, 100);
  std::vector<Pairer::Tick> ready;
  std::vector<Pairer::Skipped> skipped;
  p.addOdom(5, "o");
  p.addJoints(5, 7);
  p.take(&ready, &skipped);
  ASSERT_EQ(ready.size(), 1u);
  EXPECT_EQ(ready[0].energy, 0.0);
}

TEST(StampPairer, SkipsATickWhoseTopicAlreadySentALaterStamp) {
  Pairer p(false, 100);
  std::vector<Pairer::Tick> ready;
  std::vector<Pairer::Skipped> skipped;
  p.addJoints(10, 1);  // its odometry was lost
  p.take(&ready, &skipped);
  EXPECT_TRUE(skipped.empty()) << "odometry of 10 may still come";
  p.addOdom(20, "o20");
  p.addJoints(20, 2);
  p.take(&ready, &skipped);
  ASSERT_EQ(skipped.size(), 1u);
  EXPECT_EQ(skipped[0].stamp, 10);
  EXPECT_FALSE(skipped[0].odom);
  EXPECT_TRUE(skipped[0].joints);
  EXPECT_EQ(stamps(ready), (std::vector<std::int64_t>{20}));
}

TEST(StampPairer, ATopicThatStoppedFillsTheWindowAndTheOldestIsSkipped) {
  Pairer p(true, 3);  // energy never comes
  std::vector<Pairer::Tick> ready;
  std::vector<Pairer::Skipped> skipped;
  for (int k = 1; k <= 5; ++k) {
    p.addOdom(k, "o");
    p.addJoints(k, k);
  }
  p.take(&ready, &skipped);
  EXPECT_TRUE(ready.empty());
  ASSERT_EQ(skipped.size(), 2u);
  EXPECT_EQ(skipped[0].stamp, 1);
  EXPECT_FALSE(skipped[0].energy);
  EXPECT_EQ(p.waiting(), 3u);
  p.clear();
  EXPECT_EQ(p.waiting(), 0u);
}

#include "asc_fish/core/learning/replay_buffer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace asc_fish {
namespace {

Eigen::VectorXd v2(double a, double b) { return (Eigen::VectorXd(2) << a, b).finished(); }

TEST(ReplayBuffer, SamplesOnlyStoredTransitionsWithTheirFields) {
  ReplayBuffer<double> buf(2, 1, 10);
  for (int i = 0; i < 5; ++i) {
    buf.add(v2(i, -i), Eigen::VectorXd::Constant(1, 0.1 * i), 10.0 * i, v2(i + 1, -i - 1), i == 4);
  }
  EXPECT_EQ(buf.size(), 5);
  Rng rng(1);
  ReplayBuffer<double>::Batch b;
  buf.sample(200, rng, b);
  std::set<int> seen;
  for (int j = 0; j < 200; ++j) {
    const int i = static_cast<int>(b.obs(0, j));
    ASSERT_GE(i, 0);
    ASSERT_LT(i, 5);
    seen.insert(i);
    EXPECT_EQ(b.obs(1, j), -i);
    EXPECT_DOUBLE_EQ(b.action(0, j), 0.1 * i);
    EXPECT_EQ(b.reward[j], 10.0 * i);
    EXPECT_EQ(b.next_obs(0, j), i + 1);
    EXPECT_EQ(b.done[j], i == 4 ? 1.0 : 0.0);
  }
  EXPECT_EQ(seen.size(), 5u);  // uniform over what is stored
}

TEST(ReplayBuffer, OverwritesTheOldestWhenFull) {
  ReplayBuffer<float> buf(2, 1, 3);
  for (int i = 0; i < 7; ++i) buf.add(v2(i, 0), Eigen::VectorXd::Zero(1), 0.0, v2(0, 0), false);
  EXPECT_EQ(buf.size(), 3);
  Rng rng(2);
  ReplayBuffer<float>::Batch b;
  buf.sample(100, rng, b);
  EXPECT_GE(b.obs.row(0).minCoeff(), 4.0f);
  EXPECT_LE(b.obs.row(0).maxCoeff(), 6.0f);
}

// A checkpointed buffer, full and wrapped or partly filled, samples and goes on as the original.
TEST(ReplayBuffer, SaveAndLoadRestoreTheTransitionsAndTheRingPosition) {
  for (int stored : {2, 7}) {
    ReplayBuffer<float> a(2, 1, 3);
    for (int i = 0; i < stored; ++i) a.add(v2(i, -i), Eigen::VectorXd::Constant(1, i), i, v2(i, 1), i % 2 == 0);
    BinaryWriter w;
    a.save(w);
    ReplayBuffer<float> b(2, 1, 3);
    BinaryReader r(w.finish(), "test buffer");
    b.load(r);
    r.verifyChecksum();
    a.add(v2(9, 9), Eigen::VectorXd::Constant(1, 9), 9, v2(9, 9), false);
    b.add(v2(9, 9), Eigen::VectorXd::Constant(1, 9), 9, v2(9, 9), false);
    ASSERT_EQ(a.size(), b.size());
    Rng ra(5), rb(5);
    ReplayBuffer<float>::Batch ba, bb;
    a.sample(50, ra, ba);
    b.sample(50, rb, bb);
    EXPECT_EQ(ba.obs, bb.obs) << stored;
    EXPECT_EQ(ba.action, bb.action);
    EXPECT_EQ(ba.reward, bb.reward);
    EXPECT_EQ(ba.next_obs, bb.next_obs);
    EXPECT_EQ(ba.done, bb.done);

    ReplayBuffer<float> other(2, 1, 4);
    BinaryReader r2(w.finish(), "test buffer");
    EXPECT_THROW(other.load(r2), std::runtime_error) << "another capacity";
    EXPECT_EQ(other.size(), 0);
  }
}

TEST(ReplayBuffer, RefusesBadTransitions) {
  ReplayBuffer<double> buf(2, 1, 3);
  const double nan = std::nan("");
  EXPECT_THROW(buf.add(v2(nan, 0), Eigen::VectorXd::Zero(1), 0.0, v2(0, 0), false), std::invalid_argument);
  EXPECT_THROW(buf.add(v2(0, 0), Eigen::VectorXd::Zero(1), INFINITY, v2(0, 0), false), std::invalid_argument);
  EXPECT_THROW(buf.add(v2(0, 0), Eigen::VectorXd::Zero(2), 0.0, v2(0, 0), false), std::invalid_argument);
  EXPECT_EQ(buf.size(), 0);
  Rng rng(1);
  ReplayBuffer<double>::Batch b;
  EXPECT_THROW(buf.sample(1, rng, b), std::logic_error);
  EXPECT_THROW(ReplayBuffer<double>(0, 1, 3), std::invalid_argument);
}

}  // namespace
}  // namespace asc_fish

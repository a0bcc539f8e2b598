// spreadOf / formatSpread: the "median [min, max]" of the evaluation tools.
#include "asc_fish/core/util/spread.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace asc_fish;

TEST(Spread, OddAndEvenCountsInAnyOrder) {
  const Spread odd = spreadOf({5.0, 1.0, 3.0});
  EXPECT_EQ(odd.n, 3u);
  EXPECT_DOUBLE_EQ(odd.median, 3.0);
  EXPECT_DOUBLE_EQ(odd.min, 1.0);
  EXPECT_DOUBLE_EQ(odd.max, 5.0);
  const Spread even = spreadOf({4.0, -2.0, 1.0, 2.0});
  EXPECT_DOUBLE_EQ(even.median, 1.5);
  EXPECT_DOUBLE_EQ(even.min, -2.0);
  EXPECT_DOUBLE_EQ(even.max, 4.0);
  const Spread one = spreadOf({7.0});
  EXPECT_DOUBLE_EQ(one.median, 7.0);
  EXPECT_DOUBLE_EQ(one.min, 7.0);
}

TEST(Spread, AnEmptySampleHasNoNumbers) {
  const Spread s = spreadOf({});
  EXPECT_EQ(s.n, 0u);
  EXPECT_TRUE(std::isnan(s.median));
  EXPECT_TRUE(std::isnan(s.max));
  EXPECT_EQ(formatSpread(s), "-");
}

TEST(Spread, AnInfiniteMiddleValueStaysInTheMedian) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(spreadOf({1.0, inf}).median, inf);
  EXPECT_EQ(spreadOf({1.0, 2.0, inf}).max, inf);
  EXPECT_DOUBLE_EQ(spreadOf({1.0, 2.0, inf}).median, 2.0);
}

TEST(Spread, FormatsMedianAndRange) {
  EXPECT_EQ(formatSpread(spreadOf({0.5, 12.3456, 3.0})), "3 [0.5, 12.3]");
  EXPECT_EQ(formatSpread(spreadOf({0.5, 12.3456, 3.0}), "%.2f"), "3.00 [0.50, 12.35]");
}

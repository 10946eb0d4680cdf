// The order statistics against hand-computed values: odd and even counts, unsorted input, the
// caller's vector untouched, and the empty case.
#include "common/statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace forearm;

TEST(Statistics, MedianOfOddAndEvenCounts) {
  EXPECT_DOUBLE_EQ(median({5.0, 1.0, 3.0}), 3.0);
  EXPECT_DOUBLE_EQ(median({4.0, 1.0, 3.0, 2.0}), 2.5);  // (2 + 3) / 2
  EXPECT_DOUBLE_EQ(median({7.0}), 7.0);
  EXPECT_TRUE(std::isnan(median({})));
}

TEST(Statistics, TheCallersOrderIsKept) {
  const std::vector<double> v{9.0, -1.0, 4.0, 0.5};
  EXPECT_DOUBLE_EQ(median(v), 2.25);
  EXPECT_EQ(v, (std::vector<double>{9.0, -1.0, 4.0, 0.5}));
}

TEST(Statistics, SampleQuantileIsTheSampleOfRankFloorQn) {
  const std::vector<double> v{10, 0, 9, 1, 8, 2, 7, 3, 6, 4};  // 0 … 4, 6 … 10
  EXPECT_DOUBLE_EQ(sample_quantile(v, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(sample_quantile(v, 0.5), 6.0);    // rank 5 of 0-based sorted
  EXPECT_DOUBLE_EQ(sample_quantile(v, 0.95), 10.0);  // rank 9
  EXPECT_DOUBLE_EQ(sample_quantile(v, 1.0), 10.0);   // clamped to the last
  EXPECT_TRUE(std::isnan(sample_quantile({}, 0.5)));
}

// Nearest-rank latency percentiles (common/latency_stats.hpp) against hand-counted sets.
#include "common/latency_stats.hpp"

#include <gtest/gtest.h>

namespace forearm {
namespace {

TEST(LatencyStats, NearestRankOfOneToHundred) {
  std::vector<double> v;
  for (int i = 100; i >= 1; --i) v.push_back(i);  // order must not matter
  const LatencySummary s = summarize_latencies(v);
  EXPECT_EQ(s.count, 100);
  EXPECT_EQ(s.p50, 50);
  EXPECT_EQ(s.p99, 99);
  EXPECT_EQ(s.max, 100);
}

TEST(LatencyStats, SmallSetsGiveSamplesThatHappened) {
  const LatencySummary s = summarize_latencies({3.0, 1.0, 2.0});
  EXPECT_EQ(s.p50, 2.0);  // rank ceil(1.5) = 2
  EXPECT_EQ(s.p99, 3.0);  // rank ceil(2.97) = 3
  EXPECT_EQ(s.max, 3.0);
  const LatencySummary one = summarize_latencies({7.5});
  EXPECT_EQ(one.p50, 7.5);
  EXPECT_EQ(one.p99, 7.5);
}

TEST(LatencyStats, EmptyIsAllZero) {
  const LatencySummary s = summarize_latencies({});
  EXPECT_EQ(s.count, 0);
  EXPECT_EQ(s.p99, 0);
}

}  // namespace
}  // namespace forearm

#pragma once
// Latency figures as forearm reports them everywhere: p50, p99 and max of a set of measured delays.
// Nearest-rank percentiles of the samples themselves, no interpolation, so a reported p99 is a
// delay that actually happened.

#include <cstdint>
#include <vector>

namespace forearm {

struct LatencySummary {
  int64_t count = 0;
  double p50 = 0;  // same unit as the samples; all 0 when count is 0
  double p99 = 0;
  double max = 0;
};

// Nearest rank: the smallest sample with at least p % of the samples ≤ it.
LatencySummary summarize_latencies(std::vector<double> samples);

}  // namespace forearm

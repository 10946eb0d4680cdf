#include "common/latency_stats.hpp"

#include <algorithm>
#include <cmath>

namespace forearm {

namespace {

double nearest_rank(const std::vector<double>& sorted, double p) {
  const size_t n = sorted.size();
  const size_t rank = size_t(std::ceil(p / 100.0 * double(n)));
  return sorted[std::min(n, std::max<size_t>(rank, 1)) - 1];
}

}  // namespace

LatencySummary summarize_latencies(std::vector<double> samples) {
  LatencySummary s;
  s.count = int64_t(samples.size());
  if (samples.empty()) return s;
  std::sort(samples.begin(), samples.end());
  s.p50 = nearest_rank(samples, 50);
  s.p99 = nearest_rank(samples, 99);
  s.max = samples.back();
  return s;
}

}  // namespace forearm

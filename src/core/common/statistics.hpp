#pragma once
// Order statistics of a set of samples, in one place for every library (rates from time stamps,
// robust noise levels, rise times, clock glitches). Plain functions; the argument is a copy so
// the caller's order is kept.

#include <algorithm>
#include <cstddef>
#include <limits>
#include <vector>

namespace forearm {

// The median; for an even count the mean of the two middle samples. NaN for no samples.
inline double median(std::vector<double> v) {
  const size_t n = v.size();
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  const auto mid = v.begin() + n / 2;
  std::nth_element(v.begin(), mid, v.end());
  if (n % 2) return *mid;
  return 0.5 * (*std::max_element(v.begin(), mid) + *mid);
}

// The sample of rank floor(q·n) (0-based, clamped to the last): a quantile that is one of the
// samples, no interpolation. NaN for no samples.
inline double sample_quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * double(v.size())));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

}  // namespace forearm

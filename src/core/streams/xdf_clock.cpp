#include "streams/xdf_clock.hpp"

#include "common/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace forearm {

std::pair<double, double> xdf_clock_fit(const std::vector<XdfClockOffset>& offsets) {
  if (offsets.empty()) return {0.0, 0.0};
  if (offsets.size() == 1) return {offsets[0].offset_s, 0.0};
  // pyxdf's _clock_sync and _robust_fit, step by step: both sides scaled by the winsor
  // threshold, times shifted by their minimum, Huber loss minimised by 1000 ADMM iterations.
  const double w = 0.0001, rho = 1.0;
  const size_t n = offsets.size();
  std::vector<double> a1(n), y(n), z(n, 0.0), u(n, 0.0), d(n);
  double shift = INFINITY;
  for (size_t i = 0; i < n; ++i) {
    a1[i] = offsets[i].collection_time_s / w;
    y[i] = offsets[i].offset_s / w;
    shift = std::min(shift, a1[i]);
  }
  double s00 = double(n), s01 = 0, s11 = 0, aty0 = 0, aty1 = 0;
  for (size_t i = 0; i < n; ++i) {
    a1[i] -= shift;
    s01 += a1[i];
    s11 += a1[i] * a1[i];
    aty0 += y[i];
    aty1 += a1[i] * y[i];
  }
  // Cholesky of AᵀA; not positive definite (all times equal) is pyxdf's LinAlgError: no correction.
  const double l00 = std::sqrt(s00), l10 = s01 / l00, l11sq = s11 - l10 * l10;
  if (!(l11sq > 0)) return {0.0, 0.0};
  const double l11 = std::sqrt(l11sq);
  double x0 = 0, x1 = 0;
  for (int k = 0; k < 1000; ++k) {
    double r0 = aty0, r1 = aty1;
    for (size_t i = 0; i < n; ++i) {
      r0 += z[i] - u[i];
      r1 += a1[i] * (z[i] - u[i]);
    }
    const double q0 = r0 / l00, q1 = (r1 - l10 * q0) / l11;  // L q = r
    x1 = q1 / l11;                                           // Lᵀ x = q
    x0 = (q0 - l10 * x1) / l00;
    for (size_t i = 0; i < n; ++i) {
      d[i] = x0 + a1[i] * x1 - y[i] + u[i];
      const double d_inv = d[i] != 0 ? 1.0 / d[i] : 0.0;
      const double tmp = std::max(0.0, 1.0 - (1.0 + 1.0 / rho) * std::fabs(d_inv));
      z[i] = rho / (1.0 + rho) * d[i] + 1.0 / (1.0 + rho) * tmp * d[i];
      u[i] = d[i] - z[i];
    }
  }
  x0 -= x1 * shift;
  return {x0 * w, x1};
}

namespace {

// pyxdf's _segment_clock_diff: steps further from the median than thresh_stds MADs and thresh_secs.
std::vector<bool> clock_glitches(const std::vector<double>& diff, double thresh_stds,
                                 double thresh_secs) {
  const double med = median(diff);
  std::vector<double> dev(diff.size());
  for (size_t i = 0; i < diff.size(); ++i) dev[i] = std::fabs(diff[i] - med);
  const double mad = median(dev) + std::numeric_limits<double>::epsilon();
  std::vector<bool> out(diff.size());
  for (size_t i = 0; i < diff.size(); ++i)
    out[i] = std::fabs((diff[i] - med) / mad) > thresh_stds && dev[i] > thresh_secs;
  return out;
}

}  // namespace

std::vector<std::pair<size_t, size_t>> xdf_clock_segments(const std::vector<XdfClockOffset>& o) {
  if (o.size() <= 1) return {{0, 0}};
  std::vector<double> dt, dv;
  for (size_t i = 1; i < o.size(); ++i) {
    dt.push_back(o[i].collection_time_s - o[i - 1].collection_time_s);
    dv.push_back(o[i].offset_s - o[i - 1].offset_s);
  }
  const std::vector<bool> time_glitch = clock_glitches(dt, 5, 5),
                          value_glitch = clock_glitches(dv, 10, 1);
  std::vector<std::pair<size_t, size_t>> segments;
  size_t start = 0;
  for (size_t i = 0; i < dt.size(); ++i) {
    if (dt[i] < 0 || (time_glitch[i] && value_glitch[i])) {
      segments.push_back({start, i});
      start = i + 1;
    }
  }
  segments.push_back({start, o.size() - 1});
  return segments;
}

}  // namespace forearm

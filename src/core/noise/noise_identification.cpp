#include "noise/noise_identification.hpp"

#include <cmath>
#include <sstream>

namespace forearm {

std::vector<double> adev_local_slopes(const std::vector<AllanPoint>& c) {
  std::vector<double> slope(c.size(), 0.0);
  if (c.size() < 2) return slope;
  for (size_t t = 0; t < c.size(); ++t) {
    const size_t a = t == 0 ? 0 : t - 1;
    const size_t b = t + 1 < c.size() ? t + 1 : t;
    slope[t] = 0.5 * std::log(c[b].avar / c[a].avar) / std::log(c[b].tau_s / c[a].tau_s);
  }
  return slope;
}

namespace {

// Weighted fixed-slope fit of log σ = log(v) + slope·log(τ / τ_read) over points [i0, i1].
SlopeFit fit_fixed_slope(const std::vector<AllanPoint>& c, const std::vector<AllanInterval>& iv,
                         size_t i0, size_t i1, double slope, double tau_read) {
  SlopeFit f;
  double sw = 0.0, swy = 0.0;
  for (size_t t = i0; t <= i1; ++t) {
    const double w = iv[t].edf;
    const double y = 0.5 * std::log(c[t].avar) - slope * std::log(c[t].tau_s / tau_read);
    sw += w;
    swy += w * y;
  }
  f.found = sw > 0;
  f.value = std::exp(swy / sw);
  f.range = {c[i0].tau_s, c[i1].tau_s};
  f.points = static_cast<int>(i1 - i0 + 1);
  return f;
}

// The longest run of consecutive points in [lo, hi) whose local slope is within tol of target.
bool longest_run(const std::vector<double>& slope, size_t lo, size_t hi, double target, double tol,
                 size_t& best0, size_t& best1) {
  size_t best_len = 0;
  size_t run0 = lo;
  for (size_t t = lo; t <= hi; ++t) {
    const bool ok = t < hi && std::fabs(slope[t] - target) <= tol;
    if (!ok) {
      if (t > run0 && t - run0 > best_len) {
        best_len = t - run0;
        best0 = run0;
        best1 = t - 1;
      }
      run0 = t + 1;
    }
  }
  return best_len > 0;
}

SlopeFit find_and_fit(const std::vector<AllanPoint>& c, const std::vector<AllanInterval>& iv,
                      const std::vector<double>& slope, size_t lo, size_t hi, double target,
                      const std::optional<TauRange>& given, const NoiseIdentificationSettings& s,
                      double tau_read, const char* what) {
  std::ostringstream note;
  size_t i0 = 0, i1 = 0;
  if (given) {
    bool any = false;
    for (size_t t = 0; t < c.size(); ++t) {
      if (c[t].tau_s >= given->lo_s * (1 - 1e-12) && c[t].tau_s <= given->hi_s * (1 + 1e-12)) {
        if (!any) i0 = t;
        i1 = t;
        any = true;
      }
    }
    if (!any) {
      SlopeFit f;
      note << "no tau of the grid in the given " << what << " range " << given->lo_s << ".."
           << given->hi_s << " s";
      f.note = note.str();
      return f;
    }
    SlopeFit f = fit_fixed_slope(c, iv, i0, i1, target, tau_read);
    f.note = "range given";
    return f;
  }
  if (hi <= lo || !longest_run(slope, lo, hi, target, s.slope_tolerance, i0, i1) ||
      int(i1 - i0 + 1) < s.min_points) {
    SlopeFit f;
    note << "no region of slope " << (target > 0 ? "+" : "") << target << " +- "
         << s.slope_tolerance << " with at least " << s.min_points << " points";
    f.note = note.str();
    return f;
  }
  SlopeFit f = fit_fixed_slope(c, iv, i0, i1, target, tau_read);
  note << "longest run of local slope " << (target > 0 ? "+" : "") << target << " +- "
       << s.slope_tolerance;
  f.note = note.str();
  return f;
}

}  // namespace

NoiseTerms identify_noise(const std::vector<AllanPoint>& c, const std::vector<AllanInterval>& iv,
                          const NoiseIdentificationSettings& s) {
  NoiseTerms r;
  size_t usable = 0;  // points [0, usable) have enough clusters; the grid is ascending in τ
  while (usable < c.size() && c[usable].n_clusters >= s.min_clusters) ++usable;
  if (usable == 0) return r;
  size_t t_min = 0;
  for (size_t t = 1; t < usable; ++t) {
    if (c[t].avar < c[t_min].avar) t_min = t;
  }
  r.adev_min = std::sqrt(c[t_min].avar);
  r.adev_min_ci_lo = iv[t_min].lo;
  r.adev_min_ci_hi = iv[t_min].hi;
  r.tau_at_min_s = c[t_min].tau_s;
  r.bias_instability = r.adev_min / kBiasInstabilityFactor;
  r.minimum_found = t_min + 1 < usable && t_min > 0;
  const std::vector<double> slope = adev_local_slopes(c);
  // The random walk lives left of the minimum, the rate random walk right of it.
  r.random_walk =
      find_and_fit(c, iv, slope, 0, t_min, -0.5, s.white_range, s, s.white_read_tau_s, "white");
  r.rate_random_walk =
      find_and_fit(c, iv, slope, t_min + 1, usable, +0.5, s.rrw_range, s, s.rrw_read_tau_s, "rrw");
  return r;
}

}  // namespace forearm

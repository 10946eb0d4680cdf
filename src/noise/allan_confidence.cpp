#include "noise/allan_confidence.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace forearm {

std::string noise_type_name(AllanNoiseType t) {
  switch (t) {
    case AllanNoiseType::kWhite:
      return "white";
    case AllanNoiseType::kFlicker:
      return "flicker";
    case AllanNoiseType::kRandomWalk:
      return "random_walk";
  }
  return "?";
}

AllanNoiseType noise_type_from_slope(double slope) {
  if (!(slope > -0.25)) return AllanNoiseType::kWhite;  // also NaN
  if (slope < 0.25) return AllanNoiseType::kFlicker;
  return AllanNoiseType::kRandomWalk;
}

double allan_edf(AllanNoiseType type, int64_t n_samples, int64_t m_in) {
  // SP 1065 counts phase points: N rate samples are N+1 phase points.
  const double N = static_cast<double>(n_samples + 1);
  const double m = static_cast<double>(m_in);
  double edf = 1.0;
  switch (type) {
    case AllanNoiseType::kWhite:
      edf = (3.0 * (N - 1.0) / (2.0 * m) - 2.0 * (N - 2.0) / N) * 4.0 * m * m / (4.0 * m * m + 5.0);
      break;
    case AllanNoiseType::kFlicker:
      edf = m_in == 1 ? 2.0 * (N - 2.0) / (2.3 * N - 4.9) : 5.0 * N * N / (4.0 * m * (N + 3.0 * m));
      break;
    case AllanNoiseType::kRandomWalk:
      edf = (N - 2.0) / m * ((N - 1.0) * (N - 1.0) - 3.0 * m * (N - 1.0) + 4.0 * m * m) /
            ((N - 3.0) * (N - 3.0));
      break;
  }
  // The formulas are fits; near the end of the record they can dip below the one difference
  // there is. Never claim less than one degree of freedom, nor more than the terms summed.
  const double terms = std::max(1.0, N - 2.0 * m);
  return std::clamp(edf, 1.0, terms);
}

namespace {

// Regularised lower incomplete gamma P(a, x): series for x < a + 1, else continued fraction
// (Numerical Recipes §6.2), in logs so large a works.
double gamma_p(double a, double x) {
  if (x <= 0) return 0.0;
  const double log_prefix = a * std::log(x) - x - std::lgamma(a);
  if (x < a + 1.0) {
    double term = 1.0 / a, sum = term;
    for (int n = 1; n < 100000; ++n) {
      term *= x / (a + n);
      sum += term;
      if (std::fabs(term) < std::fabs(sum) * 1e-16) break;
    }
    return std::exp(log_prefix) * sum;
  }
  const double tiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
  for (int i = 1; i < 100000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::fabs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::fabs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::fabs(delta - 1.0) < 1e-16) break;
  }
  return 1.0 - std::exp(log_prefix) * h;
}

// Inverse standard normal CDF (Acklam's rational approximation, ~1e-9), for the start value.
double normal_quantile(double p) {
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,  -2.759285104469687e+02,
                             1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01, -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                             3.754408661907416e+00};
  const double pl = 0.02425;
  if (p < pl) {
    const double q = std::sqrt(-2 * std::log(p));
    return (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
           ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  }
  if (p > 1 - pl) return -normal_quantile(1 - p);
  const double q = p - 0.5, r = q * q;
  return (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
         (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
}

}  // namespace

double chi2_cdf(double x, double k) { return gamma_p(0.5 * k, 0.5 * x); }

double chi2_quantile(double p, double k) {
  if (!(p > 0 && p < 1) || !(k > 0))
    throw std::invalid_argument("chi2_quantile: need 0 < p < 1 and k > 0");
  // Wilson–Hilferty start, then bisection-safeguarded Newton on the CDF.
  const double z = normal_quantile(p);
  const double h = 2.0 / (9.0 * k);
  double x = k * std::pow(std::max(1e-12, 1.0 - h + z * std::sqrt(h)), 3.0);
  if (k > 1e5) return x;  // Wilson–Hilferty is within ~1e-8 relative there
  double lo = 0.0, hi = std::max(2.0 * x, k + 40.0 * std::sqrt(2.0 * k) + 100.0);
  while (chi2_cdf(hi, k) < p) hi *= 2.0;
  if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);
  for (int it = 0; it < 200; ++it) {
    const double f = chi2_cdf(x, k) - p;
    if (f < 0)
      lo = x;
    else
      hi = x;
    // density of χ²_k at x, in logs
    const double log_pdf =
        (0.5 * k - 1.0) * std::log(x) - 0.5 * x - 0.5 * k * std::log(2.0) - std::lgamma(0.5 * k);
    const double pdf = std::exp(log_pdf);
    double next = pdf > 0 ? x - f / pdf : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::fabs(next - x) <= 1e-14 * x) return next;
    x = next;
    if (hi - lo <= 1e-15 * hi) break;
  }
  return x;
}

double allan_percentage_error(int64_t n_clusters) {
  if (n_clusters < 2) return std::numeric_limits<double>::infinity();
  return 1.0 / std::sqrt(2.0 * double(n_clusters - 1));
}

std::vector<AllanInterval> allan_intervals(const std::vector<AllanPoint>& curve, int64_t n_samples,
                                           AllanMode mode, double confidence) {
  if (!(confidence > 0 && confidence < 1))
    throw std::invalid_argument("confidence must be in (0, 1)");
  std::vector<AllanInterval> out(curve.size());
  const double p_lo = 0.5 * (1.0 - confidence), p_hi = 0.5 * (1.0 + confidence);
  for (size_t t = 0; t < curve.size(); ++t) {
    const AllanPoint& pt = curve[t];
    AllanInterval& iv = out[t];
    iv.adev = std::sqrt(pt.avar);
    iv.percentage_error = allan_percentage_error(pt.n_clusters);
    // local slope of log σ over log τ from the neighbours
    double slope = -0.5;
    if (curve.size() >= 2) {
      const size_t a = t == 0 ? 0 : t - 1;
      const size_t b = t + 1 < curve.size() ? t + 1 : t;
      const size_t aa = a == b ? a - 1 : a;
      if (curve[b].avar > 0 && curve[aa].avar > 0) {
        slope = 0.5 * std::log(curve[b].avar / curve[aa].avar) /
                std::log(curve[b].tau_s / curve[aa].tau_s);
      }
    }
    iv.noise = noise_type_from_slope(slope);
    iv.edf = mode == AllanMode::kOverlapping ? allan_edf(iv.noise, n_samples, pt.m)
                                             : allan_edf(iv.noise, pt.n_clusters, 1);
    const double k = iv.edf;
    iv.lo = std::sqrt(pt.avar * k / chi2_quantile(p_hi, k));
    iv.hi = std::sqrt(pt.avar * k / chi2_quantile(p_lo, k));
  }
  return out;
}

}  // namespace forearm

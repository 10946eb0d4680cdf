#include "noise/allan_confidence.hpp"

#include "common/enum_names.hpp"
#include "common/quaternion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace forearm {

constexpr EnumNames<AllanNoiseType, 5> kAllanNoiseTypeNames{
    {{AllanNoiseType::kWhitePm, "white_pm"},
     {AllanNoiseType::kFlickerPm, "flicker_pm"},
     {AllanNoiseType::kWhite, "white"},
     {AllanNoiseType::kFlicker, "flicker"},
     {AllanNoiseType::kRandomWalk, "random_walk"}}};

std::string noise_type_name(AllanNoiseType t) { return enum_name(kAllanNoiseTypeNames, t); }

int power_law_alpha(AllanNoiseType t) {
  switch (t) {
    case AllanNoiseType::kWhitePm:
      return 2;
    case AllanNoiseType::kFlickerPm:
      return 1;
    case AllanNoiseType::kWhite:
      return 0;
    case AllanNoiseType::kFlicker:
      return -1;
    case AllanNoiseType::kRandomWalk:
      return -2;
  }
  return 0;
}

AllanNoiseType noise_type_from_alpha(int alpha) {
  if (alpha >= 2) return AllanNoiseType::kWhitePm;
  if (alpha == 1) return AllanNoiseType::kFlickerPm;
  if (alpha == 0) return AllanNoiseType::kWhite;
  if (alpha == -1) return AllanNoiseType::kFlicker;
  return AllanNoiseType::kRandomWalk;
}

constexpr EnumNames<NoiseIdMethod, 2> kNoiseIdMethodNames{
    {{NoiseIdMethod::kLag1Acf, "lag1_acf"}, {NoiseIdMethod::kB1Ratio, "b1_ratio"}}};

std::string noise_id_method_name(NoiseIdMethod m) { return enum_name(kNoiseIdMethodNames, m); }

namespace {

// ---- Greenhall & Riley 2003 (eq. numbers of Greenhall's 2004 write-up, as allantools' ci.py):
// the edf of a variance built from d-th differences (d = 2 for ADEV) of the phase filtered by
// F (F = m: unmodified) at stride τ/S, from the generalised autocovariance of power-law phase.
using Real = long double;  // F = m up to 10⁶⁺: the second difference at 1/F needs the digits
constexpr int kJmax = 100;

Real greenhall_sw(Real t, int alpha) {  // eq. 7
  const Real a = std::fabs(t);
  switch (alpha) {
    case 2:
      return -a;
    case 1:
      return a == 0 ? 0 : t * t * std::log(a);
    case 0:
      return a * a * a;
    case -1:
      return a == 0 ? 0 : t * t * t * t * std::log(a);
    default:  // −2
      return a * a * a * a * a;
  }
}

Real greenhall_sx(Real t, Real F, int alpha) {  // eq. 8; F = ∞ is the limit sw(t, α + 2)
  if (std::isinf(F)) return greenhall_sw(t, alpha + 2);
  return F * F *
         (2 * greenhall_sw(t, alpha) - greenhall_sw(t - 1 / F, alpha) -
          greenhall_sw(t + 1 / F, alpha));
}

Real greenhall_sz(Real t, Real F, int alpha) {  // eq. 9, d = 2
  return 6 * greenhall_sx(t, F, alpha) - 4 * greenhall_sx(t - 1, F, alpha) -
         4 * greenhall_sx(t + 1, F, alpha) + greenhall_sx(t - 2, F, alpha) +
         greenhall_sx(t + 2, F, alpha);
}

Real greenhall_basic_sum(Real J, Real M, Real S, Real F, int alpha) {  // eq. 10
  const Real z0 = greenhall_sz(0, F, alpha);
  const Real zJ = greenhall_sz(J / S, F, alpha);
  Real sum = z0 * z0 + (1 - J / M) * zJ * zJ;
  for (int64_t j = 1; j < static_cast<int64_t>(J); ++j) {
    const Real z = greenhall_sz(j / S, F, alpha);
    sum += 2 * (1 - j / M) * z * z;
  }
  return sum;
}

// Greenhall's Table 2 (d = 2 column), the r → ∞ fit 1/edf = (a0 − a1/r)/r; Table 3 for α = 1.
struct A0A1 {
  double a0, a1;
};
A0A1 greenhall_table2(int alpha) {
  switch (alpha) {
    case 1:
      return {790.0, 410.0};
    case 0:
      return {2.0 / 3.0, 1.0 / 3.0};
    case -1:
      return {0.852, 0.375};
    default:
      return {1.079, 0.368};
  }
}
constexpr double kTable3B0 = 15.23, kTable3B1 = 12.0;

}  // namespace

double allan_edf(AllanNoiseType type, int64_t n_samples, int64_t m_in, AllanMode mode) {
  if (m_in < 1 || 2 * m_in > n_samples)
    throw std::invalid_argument("allan_edf: need 1 <= m <= N/2 (m = " + std::to_string(m_in) +
                                ", N = " + std::to_string(n_samples) + ")");
  const int alpha = power_law_alpha(type);
  const Real m = static_cast<Real>(m_in);
  const Real N = static_cast<Real>(n_samples + 1);  // phase points
  const Real S = mode == AllanMode::kOverlapping ? m : 1;
  const Real L = 1 + 2 * m;                        // m/F + m·d with F = m, d = 2
  const Real M = 1 + std::floor(S * (N - L) / m);  // terms summed
  const Real J = std::min(M, 3 * S);               // (d + 1)·S
  const Real r = M / S;
  const Real inf = std::numeric_limits<Real>::infinity();
  Real inv = 0;
  if (alpha == 2) {
    // White PM: the second differences are correlated only at lags k·m, ρ_k = (−1)^k C(4, 2+k)/6,
    // so 1/edf = (1 + 2 Σ_{k<r, k≤2} (1 − k/r) ρ_k²)/M exactly (Greenhall's case 4; its r > d
    // form is this sum with both k).
    const Real rho2[3] = {1, 16.0L / 36, 1.0L / 36};
    Real sum = 1;
    for (int k = 1; k <= 2 && k < r; ++k) sum += 2 * (1 - k / r) * rho2[k];
    inv = sum / M;
  } else if (alpha == 1) {
    const Real b = kTable3B0 + kTable3B1 * std::log(m);
    if (J <= kJmax) {
      const Real z0 = greenhall_sz(0, m, 1);
      inv = greenhall_basic_sum(J, M, S, m, 1) / (z0 * z0 * M);
    } else if (r > 3) {
      const A0A1 t = greenhall_table2(1);
      inv = (t.a0 - t.a1 / r) / (b * b * r);
    } else {
      const Real mp = kJmax / r;
      inv = greenhall_basic_sum(kJmax, kJmax, mp, mp, 1) / (b * b * kJmax);
    }
  } else {
    if (J <= kJmax) {
      const Real F = 3 * m <= kJmax ? m : inf;
      const Real z0 = greenhall_sz(0, F, alpha);
      inv = greenhall_basic_sum(J, M, S, F, alpha) / (z0 * z0 * M);
    } else if (r > 3) {
      const A0A1 t = greenhall_table2(alpha);
      inv = (t.a0 - t.a1 / r) / r;
    } else {
      const Real mp = kJmax / r;
      const Real z0 = greenhall_sz(0, inf, alpha);
      inv = greenhall_basic_sum(kJmax, kJmax, mp, inf, alpha) / (z0 * z0 * kJmax);
    }
  }
  return static_cast<double>(1 / inv);
}

namespace {

// Least-squares residual of a quadratic in k (Riley: remove frequency offset and drift).
void remove_quadratic(std::vector<double>& x) {
  const size_t n = x.size();
  const double c = 0.5 * (n - 1), h = std::max<double>(c, 1);
  double A[3][4] = {};
  for (size_t k = 0; k < n; ++k) {
    const double u = (k - c) / h, p[3] = {1, u, u * u};
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) A[i][j] += p[i] * p[j];
      A[i][3] += p[i] * x[k];
    }
  }
  for (int i = 0; i < 3; ++i) {  // Gauss–Jordan; the basis is well conditioned on [−1, 1]
    for (int j = 0; j < 3; ++j) {
      if (j == i) continue;
      const double f = A[j][i] / A[i][i];
      for (int k = i; k < 4; ++k) A[j][k] -= f * A[i][k];
    }
  }
  const double q[3] = {A[0][3] / A[0][0], A[1][3] / A[1][1], A[2][3] / A[2][2]};
  for (size_t k = 0; k < n; ++k) {
    const double u = (k - c) / h;
    x[k] -= q[0] + q[1] * u + q[2] * u * u;
  }
}

double lag1_acf(const std::vector<double>& x) {
  double mean = 0;
  for (double v : x) mean += v;
  mean /= x.size();
  double num = 0, den = 0;
  for (size_t k = 0; k < x.size(); ++k) {
    const double a = x[k] - mean;
    den += a * a;
    if (k + 1 < x.size()) num += a * (x[k + 1] - mean);
  }
  return den > 0 ? num / den : 0;
}

PowerLawId lag1_acf_id(const std::vector<double>& s, int64_t m, int64_t points) {
  std::vector<double> x(points);
  for (int64_t k = 0; k < points; ++k) x[k] = s[k * m];
  remove_quadratic(x);
  for (int d = 0;; ++d) {
    const double r1 = lag1_acf(x);
    const double rho = r1 / (1 + r1);
    if (rho < 0.25 || d >= 2) {
      PowerLawId id;
      id.method = NoiseIdMethod::kLag1Acf;
      id.alpha = static_cast<double>(-2 * (rho + d) + 2);
      const int a = static_cast<int>(-std::nearbyint(static_cast<double>(2 * rho))) - 2 * d + 2;
      id.type = noise_type_from_alpha(a);
      return id;
    }
    for (size_t k = 0; k + 1 < x.size(); ++k) x[k] = x[k + 1] - x[k];
    x.pop_back();
  }
}

// Howe, Beard, Greenhall & Riley (2000) Table 3: expected B1 for n averages and ADEV exponent μ.
double b1_theory(double n, int mu) {
  if (mu == -1) return 1.0;
  if (mu == 0) return n * std::log(n) / (2.0 * (n - 1.0) * std::log(2.0));
  return n * (1.0 - std::pow(n, mu)) / (2.0 * (n - 1.0) * (1.0 - std::pow(2.0, mu)));
}

PowerLawId b1_ratio_id(const std::vector<double>& s, int64_t m, NoiseIdScratch* scratch) {
  const int64_t N = static_cast<int64_t>(s.size()) - 1, n = N / m;
  Real mean = 0;
  std::vector<Real> y(n);
  for (int64_t k = 0; k < n; ++k) mean += y[k] = (Real(s[(k + 1) * m]) - s[k * m]) / m;
  mean /= n;
  Real var = 0, avar = 0;
  for (int64_t k = 0; k < n; ++k) {
    var += (y[k] - mean) * (y[k] - mean);
    if (k + 1 < n) avar += (y[k + 1] - y[k]) * (y[k + 1] - y[k]);
  }
  PowerLawId id;
  id.method = NoiseIdMethod::kB1Ratio;
  const double b1 = avar > 0 ? static_cast<double>((var / (n - 1)) / (avar / (2 * (n - 1)))) : 1;
  int mu = -2;  // the candidate μ = −2 … 1 whose geometric-mean boundaries bracket B1
  while (mu < 1 && b1 > std::sqrt(b1_theory(n, mu) * b1_theory(n, mu + 1))) ++mu;
  if (mu > -2) {
    id.type = noise_type_from_alpha(-mu - 1);
  } else {
    // PM: R(n) = Mod σ²/σ² is 1/m for white PM, larger for flicker PM (IEEE 1139). Mod σ² needs
    // 3m ≤ N; beyond that white PM, the common IMU case (quantisation).
    id.type = AllanNoiseType::kWhitePm;
    if (3 * m <= N) {
      // Mod σ² from the running sum T of s: the window sum of m second differences starting at
      // j is T[j+3m] − 3T[j+2m] + 3T[j+m] − T[j]. Both means are taken every m/16 steps: terms
      // closer than that are almost the same, and the cost is ~16·N/m instead of 3N.
      if (scratch->t.empty()) {
        scratch->t.resize(s.size() + 1);
        Real acc = 0;
        scratch->t[0] = 0;
        for (size_t k = 0; k < s.size(); ++k) scratch->t[k + 1] = static_cast<double>(acc += s[k]);
      }
      const std::vector<double>& T = scratch->t;
      const int64_t step = std::max<int64_t>(1, m / 16);
      double mod = 0, all = 0;
      int64_t n_mod = 0, n_all = 0;
      for (int64_t j = 0; j + 3 * m <= N + 1; j += step, ++n_mod) {
        const double w = (T[j + 3 * m] - T[j]) - 3.0 * (T[j + 2 * m] - T[j + m]);
        mod += w * w;
      }
      for (int64_t i = 0; i + 2 * m <= N; i += step, ++n_all) {
        const double z = (s[i + 2 * m] - s[i + m]) - (s[i + m] - s[i]);
        all += z * z;
      }
      const double rn = (mod / n_mod) / (double(m) * m * (all / n_all));
      const double pi2 = kPi * kPi;
      const double rn_flicker = (3.0 * std::log(256.0 / 27.0) / (8.0 * pi2)) /
                                ((1.038 + 3.0 * std::log(kPi * m)) / (4.0 * pi2));
      if (rn > std::sqrt(rn_flicker / m)) id.type = AllanNoiseType::kFlickerPm;
    }
  }
  id.alpha = power_law_alpha(id.type);
  return id;
}

}  // namespace

PowerLawId identify_power_law(const std::vector<double>& s, int64_t m, NoiseIdScratch* scratch) {
  NoiseIdScratch local;
  if (!scratch) scratch = &local;
  const int64_t N = static_cast<int64_t>(s.size()) - 1;
  if (m < 1 || 2 * m > N)
    throw std::invalid_argument("identify_power_law: need 1 <= m <= N/2 (m = " + std::to_string(m) +
                                ", N = " + std::to_string(N) + ")");
  const int64_t points = N / m + 1;  // decimated phase
  if (points >= 30) return lag1_acf_id(s, m, std::min(points, kNoiseIdMaxPoints));
  return b1_ratio_id(s, m, scratch);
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

std::vector<AllanInterval> allan_intervals(const std::vector<AllanPoint>& curve,
                                           const std::vector<double>& s, AllanMode mode,
                                           double confidence) {
  if (!(confidence > 0 && confidence < 1))
    throw std::invalid_argument("confidence must be in (0, 1)");
  const int64_t n_samples = static_cast<int64_t>(s.size()) - 1;
  std::vector<AllanInterval> out(curve.size());
  NoiseIdScratch scratch;
  const double p_lo = 0.5 * (1.0 - confidence), p_hi = 0.5 * (1.0 + confidence);
  for (size_t t = 0; t < curve.size(); ++t) {
    const AllanPoint& pt = curve[t];
    AllanInterval& iv = out[t];
    iv.adev = std::sqrt(pt.avar);
    iv.percentage_error = allan_percentage_error(pt.n_clusters);
    const PowerLawId id = identify_power_law(s, pt.m, &scratch);
    iv.noise = id.type;
    iv.noise_id = id.method;
    // Two clusters: B1 is 1 whatever the noise, so the shorter τ's type is the best there is.
    if (n_samples / pt.m < 3 && t > 0) iv.noise = out[t - 1].noise;
    iv.edf = allan_edf(iv.noise, n_samples, pt.m, mode);
    const double k = iv.edf;
    iv.lo = std::sqrt(pt.avar * k / chi2_quantile(p_hi, k));
    iv.hi = std::sqrt(pt.avar * k / chi2_quantile(p_lo, k));
  }
  return out;
}

}  // namespace forearm

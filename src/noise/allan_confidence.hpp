#pragma once
// Confidence intervals of an Allan deviation estimate.
//
// Model: σ̂² · edf / σ² is χ²-distributed with `edf` equivalent degrees of freedom (NIST SP 1065
// §5.3, eq. 52), so the interval of σ² at confidence p is
//   [edf·σ̂² / χ²_{edf}((1+p)/2),  edf·σ̂² / χ²_{edf}((1−p)/2)].
// edf: the empirical formulas of Howe, Allan & Barnes for the overlapping ADEV (SP 1065 Table 5)
// for white FM (ADEV slope −1/2), flicker FM (slope 0) and random-walk FM (slope +1/2), with the
// noise type at each τ taken from the local slope of the measured curve. A non-overlapping
// estimate at m is the overlapping one of the decimated series at m = 1 with ⌊N/m⌋ samples, so
// the same formulas apply with N → ⌊N/m⌋ and m → 1.
// Also the simple percentage error of thesis eq. 3.19, I = 1/√(2(n−1)), n = ⌊N/m⌋ clusters.

#include "noise/allan_deviation.hpp"

#include <string>
#include <vector>

namespace forearm {

// Power-law noise of the rate data, named by its effect on the ADEV slope.
enum class AllanNoiseType { kWhite, kFlicker, kRandomWalk };
std::string noise_type_name(AllanNoiseType t);  // "white" | "flicker" | "random_walk"

// Nearest of the three from a local log-log ADEV slope μ/2 (−1/2, 0, +1/2).
AllanNoiseType noise_type_from_slope(double adev_slope);

// SP 1065 Table 5 edf for overlapping ADEV of n_samples rate samples at averaging factor m.
double allan_edf(AllanNoiseType type, int64_t n_samples, int64_t m);

// Quantile of the χ² distribution with k > 0 (real) degrees of freedom: P(X ≤ x) = p.
double chi2_quantile(double p, double k);
// Its CDF, the regularised lower incomplete gamma P(k/2, x/2).
double chi2_cdf(double x, double k);

// Thesis eq. 3.19 for n clusters.
double allan_percentage_error(int64_t n_clusters);

struct AllanInterval {
  double adev = 0.0;
  double lo = 0.0, hi = 0.0;  // ADEV bounds
  double edf = 0.0;
  AllanNoiseType noise = AllanNoiseType::kWhite;
  double percentage_error = 0.0;  // eq. 3.19
};

// Intervals at every point of one curve at confidence p (e.g. 0.683 for the thesis' 1σ).
// n_samples is the N of the record; the noise type at each τ comes from the slope between the
// neighbouring points (one-sided at the ends).
std::vector<AllanInterval> allan_intervals(const std::vector<AllanPoint>& curve, int64_t n_samples,
                                           AllanMode mode, double confidence);

}  // namespace forearm

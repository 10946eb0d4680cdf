#pragma once
// Confidence intervals of an Allan deviation estimate, as Stable32 computes them.
//
// Model: σ̂² · edf / σ² is χ²-distributed with `edf` equivalent degrees of freedom (NIST SP 1065
// §5.3, eq. 52), so the interval of σ² at confidence p is
//   [edf·σ̂² / χ²_{edf}((1+p)/2),  edf·σ̂² / χ²_{edf}((1−p)/2)].
// edf: Greenhall's generalised algorithm (C. Greenhall & W. Riley, "Uncertainty of stability
// variances based on finite differences", PTTI 2003), which Stable32 uses for overlapping and
// non-overlapping ADEV, for the five power-law noises of the rate data, S_y(f) ∝ f^α:
// white PM (α = 2, an IMU's quantisation), flicker PM (1), white FM (0, ARW/VRW), flicker FM
// (−1, bias instability), random-walk FM (−2, RRW).
// Noise type at each τ (SP 1065 §5.6, Riley's Handbook): the lag-1 autocorrelation method of
// Riley & Greenhall on the phase decimated by m when that gives ≥ 30 points; below that the B1
// ratio (standard over Allan variance of the m-averages, Barnes), with R(n) = Mod σ²/σ² telling
// white from flicker PM. With two clusters B1 is 1 for every noise: there the type of the
// next shorter τ of the curve is kept.
// Also the simple percentage error of thesis eq. 3.19, I = 1/√(2(n−1)), n = ⌊N/m⌋ clusters.

#include "noise/allan_deviation.hpp"

#include <string>
#include <vector>

namespace forearm {

// Power-law noise of the rate data, by α of S_y(f) ∝ f^α. The names of white/flicker/random
// walk FM are the ones the IMU literature uses for the rate (ARW, bias instability, RRW).
enum class AllanNoiseType { kWhitePm, kFlickerPm, kWhite, kFlicker, kRandomWalk };
// "white_pm" | "flicker_pm" | "white" | "flicker" | "random_walk"
std::string noise_type_name(AllanNoiseType t);
int power_law_alpha(AllanNoiseType t);            // 2, 1, 0, −1, −2
AllanNoiseType noise_type_from_alpha(int alpha);  // clamped to ADEV's range [−2, 2]

enum class NoiseIdMethod { kLag1Acf, kB1Ratio };
std::string noise_id_method_name(NoiseIdMethod m);  // "lag1_acf" | "b1_ratio"

struct PowerLawId {
  AllanNoiseType type = AllanNoiseType::kWhite;
  double alpha = 0.0;  // the estimate before rounding (lag-1 ACF), or the integer (B1)
  NoiseIdMethod method = NoiseIdMethod::kLag1Acf;
};

// Lag-1 ACF (Riley & Greenhall): at most this many decimated points are used (from the start
// of the record); the estimate's spread is ≈ 1/√n (0.016 here; α moves by twice that), far
// below the rounding step of α, and 92 τ of six 12-hour axes take tens of milliseconds.
constexpr int64_t kNoiseIdMaxPoints = 1 << 12;

// What identify_power_law keeps between the τ of one curve: the running sum of s, built the
// first time R(n) is needed (8 bytes per sample while one axis' intervals are computed).
struct NoiseIdScratch {
  std::vector<double> t;
};

// The noise type at averaging factor m of the record whose cumulative sum (phase / τ0) is `s`
// (N = s.size() − 1 samples, 1 ≤ m ≤ N/2).
PowerLawId identify_power_law(const std::vector<double>& s, int64_t m,
                              NoiseIdScratch* scratch = nullptr);

// Greenhall's edf of ADEV (d = 2, unmodified) of n_samples rate samples (n_samples + 1 phase
// points) at averaging factor m, overlapping (stride τ0) or non-overlapping (stride τ).
double allan_edf(AllanNoiseType type, int64_t n_samples, int64_t m, AllanMode mode);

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
  NoiseIdMethod noise_id = NoiseIdMethod::kLag1Acf;
  double percentage_error = 0.0;  // eq. 3.19
};

// Intervals at every point of one curve at confidence p (e.g. 0.683 for the thesis' 1σ), the
// curve computed from the cumulative sum `s` (its N = s.size() − 1) in `mode`.
std::vector<AllanInterval> allan_intervals(const std::vector<AllanPoint>& curve,
                                           const std::vector<double>& s, AllanMode mode,
                                           double confidence);

}  // namespace forearm

#pragma once
// Reading the noise terms off an Allan deviation curve (thesis §3.6 "Noise Identification",
// §6.1.1, §6.2.2; IEEE Std 952-1997 Annex C, Fig. 3.6):
//  - angular / velocity random walk N: a line of slope −1/2 fitted to the curve where its local
//    slope is −1/2 (± a tolerance), read at τ = 1 s: σ(τ) = N/√τ;
//  - bias instability: the minimum of the curve and its τ. Reported raw (the thesis' value,
//    Table 6.1) and divided by √(2 ln 2/π) ≈ 0.664 (IEEE 952's coefficient B);
//  - rate random walk K: a line of slope +1/2 fitted where the local slope is +1/2, read at
//    τ = 3 s: σ(τ) = K·√(τ/3).
// Lines are fitted in log-log space with the slope fixed, each point weighted by its equivalent
// degrees of freedom (the inverse variance of log σ̂ is ≈ 2·edf). The τ range of each fit is
// reported; either range can be given instead of found. Only τ with at least 9 clusters take
// part (thesis §3.6: eq. 3.19 error below 25 %), so the last, one-difference points of the
// curve cannot pose as its minimum.

#include "noise/allan_confidence.hpp"
#include "noise/allan_deviation.hpp"

#include <optional>
#include <string>
#include <vector>

namespace forearm {

// √(2 ln 2 / π): the flat ADEV of flicker rate noise in units of B (IEEE 952 C.1.3).
constexpr double kBiasInstabilityFactor = 0.6642824702679453;

struct TauRange {
  double lo_s = 0.0, hi_s = 0.0;
};

struct NoiseIdentificationSettings {
  double slope_tolerance = 0.1;  // accept points whose local slope is within this of ±1/2
  int min_points = 3;            // a fit needs at least this many points
  int64_t min_clusters = 9;      // use only τ with ≥ 9 clusters: eq. 3.19 error ≤ 25 % (§3.6)
  double white_read_tau_s = 1.0;        // thesis §3.6: read the −1/2 line at τ = 1 s
  double rrw_read_tau_s = 3.0;          // IEEE 952: read the +1/2 line at τ = 3 s
  std::optional<TauRange> white_range;  // fit these τ instead of searching
  std::optional<TauRange> rrw_range;
};

struct SlopeFit {
  bool found = false;
  double value = 0.0;  // the line read at its τ: N or K (unit·√s or unit/√s)
  TauRange range;      // τ of the first and last point used
  int points = 0;
  std::string note;  // why not found, or how the range was chosen
};

struct NoiseTerms {
  SlopeFit random_walk;   // ARW (gyro, rad/√s) or VRW (accelerometer, m/s/√s)
  double adev_min = 0.0;  // the curve minimum (thesis "bias instability"), unit
  double adev_min_ci_lo = 0.0, adev_min_ci_hi = 0.0;
  double tau_at_min_s = 0.0;
  double bias_instability = 0.0;  // adev_min / 0.664 (IEEE 952 B), unit
  bool minimum_found = false;     // false when the minimum is at the longest τ (still falling)
  SlopeFit rate_random_walk;      // RRW (rad/s/√s or m/s²/√s)
};

NoiseTerms identify_noise(const std::vector<AllanPoint>& curve,
                          const std::vector<AllanInterval>& intervals,
                          const NoiseIdentificationSettings& settings = {});

// Local log-log slope at each point (central difference, one-sided at the ends).
std::vector<double> adev_local_slopes(const std::vector<AllanPoint>& curve);

}  // namespace forearm

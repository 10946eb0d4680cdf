// Noise terms read off the ADEV of synthetic records with known parameters (IEEE 952 / thesis
// §3.6): ARW and VRW within 2 % of the truth; the bias-instability read-outs reported against
// the truth (raw minimum vs 0.664·B, and /0.664 vs B); RRW from the +1/2 line. Also the χ²
// quantiles and edf that the intervals rest on, against tabulated values.

#include "noise/allan_confidence.hpp"
#include "noise/allan_deviation.hpp"
#include "noise/allan_tau_grid.hpp"
#include "noise/noise_identification.hpp"
#include "noise/noise_processes.hpp"
#include "common/quaternion.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace forearm;

namespace {

struct Identified {
  std::vector<AllanPoint> curve;
  std::vector<AllanInterval> iv;
  NoiseTerms terms;
};

Identified identify(const NoiseSettings& s, double rate, double hours, uint64_t seed,
                    const NoiseIdentificationSettings& is = {}) {
  const int64_t n = static_cast<int64_t>(hours * 3600 * rate);
  const NoiseModel m = make_noise_model(s, rate);
  NoiseRng rng = make_noise_rng(seed);
  NoiseState st = make_noise_state(m, rng);
  CumulativeSum c;
  cumsum_reserve(c, n);
  for (int64_t i = 0; i < n; ++i) cumsum_push(c, noise_step(m, st, rng));
  Identified r;
  r.curve = allan_variance(c.s, rate, tau_grid(parse_tau_grid("log:60"), n, rate));
  r.iv = allan_intervals(r.curve, c.s, AllanMode::kOverlapping, 0.683);
  r.terms = identify_noise(r.curve, r.iv, is);
  return r;
}

}  // namespace

TEST(NoiseIdentification, GyroLikeThesisTable61) {
  // ARW 0.005 °/√s, flicker floor ≈ 0.0011 °/s (Table 6.1), 3 h at 100 Hz.
  NoiseSettings s;
  s.white_density = deg_to_rad(0.005);
  s.bias_instability = deg_to_rad(0.0011) / kBiasInstabilityFactor;
  s.flicker_tau_min_s = 20;
  s.flicker_tau_max_s = 2000;
  s.initial_bias = 0.01;
  const auto r = identify(s, 100, 3, 42);
  ASSERT_TRUE(r.terms.random_walk.found) << r.terms.random_walk.note;
  EXPECT_NEAR(r.terms.random_walk.value / s.white_density, 1.0, 0.02);
  EXPECT_LT(r.terms.random_walk.range.lo_s, 0.05);
  const double raw_err = r.terms.adev_min / (kBiasInstabilityFactor * s.bias_instability) - 1.0;
  const double b_err = r.terms.bias_instability / s.bias_instability - 1.0;
  std::printf(
      "ARW error %+.2f %%; bias instability: minimum %.3g rad/s at %.0f s vs floor %.3g (%+.1f "
      "%%), "
      "/0.664 %.3g vs B %.3g (%+.1f %%)\n",
      100 * (r.terms.random_walk.value / s.white_density - 1), r.terms.adev_min,
      r.terms.tau_at_min_s, kBiasInstabilityFactor * s.bias_instability, 100 * raw_err,
      r.terms.bias_instability, s.bias_instability, 100 * b_err);
  // The minimum of a noisy curve sits a little below the floor; both read-outs within 15 %.
  EXPECT_LT(std::fabs(raw_err), 0.15);
  EXPECT_LT(std::fabs(b_err), 0.15);
  EXPECT_TRUE(r.terms.minimum_found);
}

TEST(NoiseIdentification, AccelerometerVrwAndRateRandomWalk) {
  NoiseSettings s;
  s.white_density = 1.3e-4;   // m/s/√s (Table 6.3 y axis)
  s.rate_random_walk = 3e-6;  // m/s²/√s, crossing the white line near 40 s
  s.initial_bias = kStandardGravity;
  const auto r = identify(s, 100, 2, 7);
  ASSERT_TRUE(r.terms.random_walk.found);
  EXPECT_NEAR(r.terms.random_walk.value / s.white_density, 1.0, 0.02);
  ASSERT_TRUE(r.terms.rate_random_walk.found) << r.terms.rate_random_walk.note;
  EXPECT_NEAR(r.terms.rate_random_walk.value / s.rate_random_walk, 1.0, 0.25);
  EXPECT_GT(r.terms.rate_random_walk.range.lo_s, r.terms.tau_at_min_s);
}

TEST(NoiseIdentification, GivenRangeIsUsedAndReported) {
  NoiseSettings s;
  s.white_density = 1e-3;
  NoiseIdentificationSettings is;
  is.white_range = TauRange{0.1, 1.0};
  const auto r = identify(s, 100, 0.5, 3, is);
  ASSERT_TRUE(r.terms.random_walk.found);
  EXPECT_GE(r.terms.random_walk.range.lo_s, 0.1);
  EXPECT_LE(r.terms.random_walk.range.hi_s, 1.0);
  EXPECT_EQ(r.terms.random_walk.note, "range given");
  EXPECT_NEAR(r.terms.random_walk.value / 1e-3, 1.0, 0.03);
}

TEST(NoiseIdentification, NoRateRandomWalkInWhiteNoiseSaysWhy) {
  NoiseSettings s;
  s.white_density = 1e-3;
  const auto r = identify(s, 100, 0.5, 4);
  EXPECT_FALSE(r.terms.rate_random_walk.found);
  EXPECT_NE(r.terms.rate_random_walk.note.find("no region of slope"), std::string::npos);
}

TEST(AllanConfidence, ChiSquaredQuantilesMatchTables) {
  // Abramowitz & Stegun table 26.8 / NIST handbook values.
  EXPECT_NEAR(chi2_quantile(0.975, 1), 5.023886, 1e-5);
  EXPECT_NEAR(chi2_quantile(0.025, 10), 3.246973, 1e-5);
  EXPECT_NEAR(chi2_quantile(0.975, 100), 129.5612, 1e-3);
  // k = 2 has the closed form x = −2 ln(1 − p); k = 4: CDF 1 − e^{−x/2}(1 + x/2)
  EXPECT_NEAR(chi2_quantile(0.1585, 2.0), -2.0 * std::log(1.0 - 0.1585), 1e-10);
  const double x4 = chi2_quantile(0.8415, 4.0);
  EXPECT_NEAR(1.0 - std::exp(-x4 / 2) * (1 + x4 / 2), 0.8415, 1e-10);
  EXPECT_NEAR(chi2_cdf(chi2_quantile(0.3, 7.3), 7.3), 0.3, 1e-10);
  // large edf: Wilson–Hilferty region stays consistent with the exact inversion
  EXPECT_NEAR(chi2_quantile(0.8415, 2e5) / chi2_quantile(0.8415, 0.99e5 * 2.0202), 1.0, 1e-3);
}

TEST(AllanConfidence, EdfOfWhiteNoiseAtM1AndIntervalsCoverTruth) {
  // Greenhall's edf against SP 1065 Table 5 white FM where the two agree (away from m = 1,
  // where Table 5's fit is 15 % lower): N phase points, (3(N−1)/(2m) − 2(N−2)/N)·4m²/(4m²+5).
  const double N = 4097, mm = 64;
  EXPECT_NEAR(allan_edf(AllanNoiseType::kWhite, 4096, 64, AllanMode::kOverlapping) /
                  ((3 * (N - 1) / (2 * mm) - 2 * (N - 2) / N) * 4 * mm * mm / (4 * mm * mm + 5)),
              1.0, 0.02);
  // Coverage: 1σ intervals of white noise records contain the true ADEV about 68 % of the time.
  int inside = 0, total = 0;
  for (uint64_t seed = 1; seed <= 60; ++seed) {
    NoiseSettings s;
    s.white_density = 1e-3;
    const NoiseModel m = make_noise_model(s, 100);
    NoiseRng rng = make_noise_rng(seed);
    NoiseState st = make_noise_state(m, rng);
    CumulativeSum c;
    for (int i = 0; i < 4000; ++i) cumsum_push(c, noise_step(m, st, rng));
    const auto curve = allan_variance(c.s, 100, {1, 10, 100, 400});
    const auto iv = allan_intervals(curve, c.s, AllanMode::kOverlapping, 0.683);
    for (size_t t = 0; t < curve.size(); ++t) {
      const double truth = model_adev(s, curve[t].tau_s);
      inside += iv[t].lo <= truth && truth <= iv[t].hi;
      ++total;
      EXPECT_LT(iv[t].lo, iv[t].adev);
      EXPECT_GT(iv[t].hi, iv[t].adev);
    }
  }
  EXPECT_NEAR(double(inside) / total, 0.683, 0.08);
  EXPECT_NEAR(allan_percentage_error(10), 1.0 / std::sqrt(18.0), 1e-15);  // eq. 3.19
}

TEST(AllanConfidence, QuantisationIsWhitePmAtShortTauAndWhiteFmAtLong) {
  // σ² = 3Q²/τ² + N²/τ crosses at τ = 3Q²/N² = 3 s: quantisation (white PM, α = 2) below,
  // white rate noise (white FM, α = 0) above; the lag-1 ACF must find each where it dominates
  // (≥ 19:1 in variance here; near the crossing the mixture reads as flicker PM).
  NoiseSettings s;
  s.white_density = 1e-4;
  s.quantization = 1e-4;
  const double rate = 100;
  const int64_t n = 2 * 3600 * 100;
  const NoiseModel m = make_noise_model(s, rate);
  NoiseRng rng = make_noise_rng(5);
  NoiseState st = make_noise_state(m, rng);
  CumulativeSum c;
  cumsum_reserve(c, n);
  for (int64_t i = 0; i < n; ++i) cumsum_push(c, noise_step(m, st, rng));
  const auto curve = allan_variance(c.s, rate, {1, 2, 4, 8, 16, 3000, 6000, 12000, 24000});
  const auto iv = allan_intervals(curve, c.s, AllanMode::kOverlapping, 0.683);
  for (size_t t = 0; t < curve.size(); ++t) {
    const AllanNoiseType want =
        curve[t].tau_s < 0.5 ? AllanNoiseType::kWhitePm : AllanNoiseType::kWhite;
    EXPECT_EQ(noise_type_name(iv[t].noise), noise_type_name(want)) << "tau " << curve[t].tau_s;
    EXPECT_EQ(iv[t].noise_id, NoiseIdMethod::kLag1Acf);
  }
}

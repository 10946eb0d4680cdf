// The noise generators against their closed forms (IEEE 952 Annex C): the measured ADEV of a
// generated record must follow model_adev, the white term must have σ = N/√dt (eq. 6.3), the
// flicker approximation must be flat at 0.664·B over its band, and a seed must give the same
// record every time.

#include "noise/allan_deviation.hpp"
#include "noise/allan_tau_grid.hpp"
#include "noise/noise_processes.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace forearm;

namespace {

std::vector<AllanPoint> adev_of(const NoiseSettings& s, double rate, int64_t n, uint64_t seed,
                                const std::string& grid) {
  const NoiseModel m = make_noise_model(s, rate);
  NoiseRng rng = make_noise_rng(seed);
  NoiseState st = make_noise_state(m, rng);
  CumulativeSum c;
  cumsum_reserve(c, n);
  for (int64_t i = 0; i < n; ++i) cumsum_push(c, noise_step(m, st, rng));
  return allan_variance(c.s, rate, tau_grid(parse_tau_grid(grid), n, rate));
}

}  // namespace

TEST(NoiseProcesses, SameSeedSameRecordOtherSeedOther) {
  NoiseSettings s;
  s.white_density = 1e-3;
  s.bias_instability = 1e-4;
  const NoiseModel m = make_noise_model(s, 100);
  NoiseRng a = make_noise_rng(5), b = make_noise_rng(5), c = make_noise_rng(6);
  NoiseState sa = make_noise_state(m, a), sb = make_noise_state(m, b), sc = make_noise_state(m, c);
  for (int i = 0; i < 1000; ++i) {
    const double x = noise_step(m, sa, a);
    EXPECT_EQ(x, noise_step(m, sb, b));
    EXPECT_NE(x, noise_step(m, sc, c));
  }
}

TEST(NoiseProcesses, WhiteNoiseHasSigmaOfEquation63) {
  NoiseSettings s;
  s.white_density = 2e-3;
  const NoiseModel m = make_noise_model(s, 400.0);
  EXPECT_DOUBLE_EQ(m.white_sigma, 2e-3 / std::sqrt(1.0 / 400.0));
  NoiseRng rng = make_noise_rng(1);
  NoiseState st = make_noise_state(m, rng);
  double sum = 0, sumsq = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double x = noise_step(m, st, rng);
    sum += x;
    sumsq += x * x;
  }
  const double sd = std::sqrt(sumsq / n - (sum / n) * (sum / n));
  EXPECT_NEAR(sd / m.white_sigma, 1.0, 0.01);  // σ of the estimate ≈ 1/√(2n) = 0.16 %
  EXPECT_NEAR(sum / n, 0.0, 5 * m.white_sigma / std::sqrt(n));
}

TEST(NoiseProcesses, FlickerModelIsFlatAtTheIeee952Level) {
  NoiseSettings s;
  s.bias_instability = 1e-4;
  s.flicker_tau_min_s = 1;
  s.flicker_tau_max_s = 1000;
  for (double tau = 1; tau <= 2000; tau *= 1.5) {
    EXPECT_NEAR(model_adev(s, tau) / (0.6642824702679453 * 1e-4), 1.0, 0.06) << "tau " << tau;
  }
}

TEST(NoiseProcesses, GeneratedRecordFollowsTheModelAdev) {
  // White + flicker + random walk + quantisation, 2 h at 50 Hz; every τ with ≥ 30 clusters
  // within 4 × its eq. 3.19 error of the closed form.
  NoiseSettings s;
  s.white_density = 1e-3;
  s.bias_instability = 1e-4;
  s.flicker_tau_min_s = 1;
  s.flicker_tau_max_s = 300;
  s.rate_random_walk = 2e-6;
  s.quantization = 2e-5;
  const double rate = 50;
  const int64_t n = static_cast<int64_t>(2 * 3600 * rate);
  const auto r = adev_of(s, rate, n, 11, "octave");
  int checked = 0;
  for (const auto& p : r) {
    if (p.n_clusters < 30) continue;
    const double tol = 4.0 / std::sqrt(2.0 * (p.n_clusters - 1));
    EXPECT_NEAR(std::sqrt(p.avar) / model_adev(s, p.tau_s), 1.0, std::max(0.03, tol))
        << "tau " << p.tau_s;
    ++checked;
  }
  EXPECT_GE(checked, 8);
}

TEST(NoiseProcesses, QuantizationNoiseFollowsSqrt3QOverTau) {
  NoiseSettings s;
  s.quantization = 1e-4;
  const auto r = adev_of(s, 100, 200000, 3, "octave");
  for (const auto& p : r) {
    if (p.n_clusters < 100) continue;
    EXPECT_NEAR(std::sqrt(p.avar) / (std::sqrt(3.0) * 1e-4 / p.tau_s), 1.0, 0.1) << p.tau_s;
  }
}

TEST(NoiseProcesses, RejectsBadSettings) {
  NoiseSettings s;
  s.white_density = -1;
  EXPECT_THROW(make_noise_model(s, 100), std::invalid_argument);
  s = {};
  EXPECT_THROW(make_noise_model(s, 0), std::invalid_argument);
  s.bias_instability = 1;
  s.flicker_tau_min_s = 10;
  s.flicker_tau_max_s = 1;
  EXPECT_THROW(make_noise_model(s, 100), std::invalid_argument);
}

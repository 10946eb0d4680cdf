// The two floors the drift figures are given against (test/support/orientation_sim_data.hpp): the
// strict one removes the true bias at every sample, the causal one holds the true bias of each
// window's start over the window. Checked against the noise model itself: on a still sensor each
// window's error is the integrated noise, whose variance follows from the white term and the
// Gauss-Markov terms of the flicker approximation (noise_processes.hpp) in closed form,
// independently of the integration the floors do.
#include "noise/noise_processes.hpp"
#include "support/orientation_sim_data.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace forearm;

namespace {

constexpr double kWindowS = 5.0;

// E[angle²] of a 5-s window on a still sensor, rad²: per axis the white part w·(σ_w dt)² and,
// for the causal floor, what the Gauss-Markov terms do after the bias was taken. The truth of
// sample k holds the terms as the sample before used them, so the window's samples a+1..a+w see
// them at lags 2..w+1 from the value taken: Var Σ_s (m_s − m_0) = σ² Σ_s Σ_t (φ^|s−t| − φ^s − φ^t
// + 1) over s, t in that range.
double expected_angle2(const SimulatedImuSettings& sim, bool causal) {
  const double dt = 1.0 / sim.rate_hz;
  const int w = int(std::lround(kWindowS * sim.rate_hz));
  double total = 0.0;
  for (int i = 0; i < 3; ++i) {
    const NoiseModel m = make_noise_model(sim.errors.gyro_noise[i], sim.rate_hz);
    EXPECT_EQ(m.rrw_step_sigma, 0.0) << "the closed form here has no random walk";
    EXPECT_EQ(m.quant_lsb, 0.0) << "nor quantisation";
    total += double(w) * std::pow(m.white_sigma * dt, 2);
    if (!causal) continue;
    for (int j = 0; j < m.markov_terms; ++j) {
      const double phi = m.markov_phi[j], var = std::pow(m.markov_sigma[j], 2);
      std::vector<double> p(size_t(w) + 2);
      p[0] = 1.0;
      for (size_t l = 1; l < p.size(); ++l) p[l] = p[l - 1] * phi;
      double sum = 0.0;
      for (int s = 2; s <= w + 1; ++s)
        for (int t = 2; t <= w + 1; ++t)
          sum += p[size_t(std::abs(s - t))] - p[size_t(s)] - p[size_t(t)] + 1.0;
      total += var * sum * dt * dt;
    }
  }
  return total;
}

double rad2_of(double rms_deg) { return std::pow(deg_to_rad(rms_deg), 2); }

TEST(DriftFloors, WithAConstantBiasTheCausalFloorIsTheStrictOne) {
  const double duration_s = 120.0;
  const test::SimRecord r = test::record(
      test::calibrated_sim("thesis", 1, test::human_forearm_motion(duration_s, 1), false),
      duration_s);
  const double causal = test::causal_floor_windows(r).rms_deg;
  const double strict = test::strict_floor_windows(r).rms_deg;
  EXPECT_GT(strict, 0.0);
  EXPECT_NEAR(causal / strict, 1.0, 1e-9);
}

TEST(DriftFloors, OnAStillSensorBothFloorsAreTheNoiseModelsClosedForm) {
  const double duration_s = 3000.0;
  for (const char* preset : {"thesis", "bmx055"}) {
    SimulatedImuSettings sim = test::calibrated_sim(preset, 3, MotionScript{}, true);
    sim.quantize = false;  // the closed form has none
    const test::SimRecord r = test::record(sim, duration_s);
    const double causal = rad2_of(test::causal_floor_windows(r).rms_deg);
    const double strict = rad2_of(test::strict_floor_windows(r).rms_deg);
    const double want_causal = expected_angle2(sim, true),
                 want_strict = expected_angle2(sim, false);
    std::printf("%s: strict %.3e rad² (closed form %.3e), causal %.3e (%.3e)\n", preset, strict,
                want_strict, causal, want_causal);
    // Some 3000 windows overlapping five-fold: a few % of sampling error.
    EXPECT_NEAR(strict / want_strict, 1.0, 0.12) << preset;
    EXPECT_NEAR(causal / want_causal, 1.0, 0.12) << preset;
    EXPECT_NEAR((causal / strict) / (want_causal / want_strict), 1.0, 0.08) << preset;
  }
  // What the bias does within 5 s is a fifth of the thesis preset's floor, under a tenth of the
  // BMX055's (bias instability 0.001 against ARW 0.005 °/√s there, 0.002 against 0.014 here).
  const SimulatedImuSettings thesis = test::calibrated_sim("thesis", 3, MotionScript{}, true);
  EXPECT_GT(expected_angle2(thesis, true) / expected_angle2(thesis, false), 1.3);
}

}  // namespace

// The noise analysis on the simulator's static records, whose noise parameters are known: the
// preset's ARW and VRW come back within 2 %, the thesis' bias-instability floor within 25 %, and
// the bias-versus-temperature characteristic of a chamber run is recovered (thesis §6.1.4).
#include "acquisition/simulated_imu.hpp"
#include "noise/allan_confidence.hpp"
#include "noise/allan_deviation.hpp"
#include "noise/allan_tau_grid.hpp"
#include "noise/noise_identification.hpp"
#include "calibration/temperature_bias.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace forearm;

namespace {

constexpr double kDeg = kPi / 180.0;

struct AxisResult {
  NoiseTerms terms;
};

// ADEV and noise terms of each of the six axes (ax ay az gx gy gz) of a static record.
std::array<NoiseTerms, 6> analyse(SimulatedImuSettings s, double hours) {
  s.motion = static_motion(axis_angle(Vec3(1, 1, 0), 0.4), 0.0);
  SimulatedImu imu(s);
  const int64_t n = int64_t(hours * 3600 * s.rate_hz);
  std::array<CumulativeSum, 6> sums;
  for (auto& c : sums) cumsum_reserve(c, n);
  for (int64_t k = 0; k < n; ++k) {
    const ImuSample x = imu.sample(k);
    for (int i = 0; i < 3; ++i) {
      cumsum_push(sums[i], x.accel_m_s2[i]);
      cumsum_push(sums[3 + i], x.gyro_rad_s[i]);
    }
  }
  std::array<NoiseTerms, 6> out;
  const auto taus = tau_grid(parse_tau_grid("log:60"), n, s.rate_hz);
  for (int a = 0; a < 6; ++a) {
    const auto curve = allan_variance(sums[a].s, s.rate_hz, taus);
    out[a] =
        identify_noise(curve, allan_intervals(curve, sums[a].s, AllanMode::kOverlapping, 0.683));
  }
  return out;
}

TEST(AllanOnSimulator, ThesisPresetNoiseIsIdentified) {
  SimulatedImuSettings s;
  s.rate_hz = 100;
  s.seed = 11;
  apply_imu_preset(s, "thesis");
  const auto r = analyse(s, 1.0);
  const double arw_deg[3] = {0.005, 0.007, 0.0037}, vrw[3] = {8.5e-5, 1.3e-4, 4.9e-4};
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(r[3 + i].random_walk.found);
    EXPECT_NEAR(r[3 + i].random_walk.value / (arw_deg[i] * kDeg), 1.0, 0.02) << "gyro axis " << i;
    ASSERT_TRUE(r[i].random_walk.found);
    EXPECT_NEAR(r[i].random_walk.value / vrw[i], 1.0, 0.02) << "accel axis " << i;
    // The ADEV minimum (the thesis' "bias instability") sits near the 0.001 °/s floor.
    EXPECT_NEAR(r[3 + i].adev_min / (0.001 * kDeg), 1.0, 0.25) << "gyro axis " << i;
  }
}

TEST(AllanOnSimulator, Bmx055PresetNoiseIncludesItsQuantisation) {
  SimulatedImuSettings s;
  s.rate_hz = 100;
  s.seed = 12;
  apply_imu_preset(s, "bmx055");
  const auto r = analyse(s, 0.5);
  // White noise and rounding to the LSB add in variance: N_eff² = N² + LSB²/12 · dt.
  const double n_accel = 150e-6 * kStandardGravity, lsb = s.accel_range.lsb();
  const double expected_vrw = std::sqrt(n_accel * n_accel + lsb * lsb / 12.0 / s.rate_hz);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(r[3 + i].random_walk.value / (0.014 * kDeg), 1.0, 0.02) << "gyro axis " << i;
    EXPECT_NEAR(r[i].random_walk.value / expected_vrw, 1.0, 0.02) << "accel axis " << i;
  }
  EXPECT_GT(expected_vrw / n_accel, 1.01);  // the quantisation term is visible
}

TEST(AllanOnSimulator, ChamberRunRecoversTheBiasTemperatureCharacteristic) {
  SimulatedImuSettings s;
  s.rate_hz = 10;  // 13 h of chamber profile in 470k samples
  s.seed = 13;
  apply_imu_preset(s, "bmx055");
  s.quantize = false;
  for (auto* noise : {&s.errors.gyro_noise, &s.errors.accel_noise})
    for (auto& n : *noise) n = NoiseSettings{};
  auto& temp = s.errors.temperature;
  temp.profile = TemperatureSettings::Profile::kChamber;
  temp.reference_c = 25.0;
  s.motion = static_motion(Quat::Identity(), 0.0);
  SimulatedImu imu(s);
  TemperatureBiasAccumulator acc;
  const int64_t n = int64_t(3 * 260 * 60 * s.rate_hz);
  for (int64_t k = 0; k < n; ++k) {
    const ImuSample x = imu.sample(k);
    const double v[6] = {x.accel_m_s2.x(), x.accel_m_s2.y(), x.accel_m_s2.z(),
                         x.gyro_rad_s.x(), x.gyro_rad_s.y(), x.gyro_rad_s.z()};
    temperature_bias_add(acc, x.temperature_c, v);
  }
  const TemperatureBiasCurve curve = temperature_bias_finish(acc);
  ASSERT_EQ(curve.poly_order, 3);
  EXPECT_GT(curve.span_c, 60.0);
  auto fitted = [&](int axis, double t) {
    const auto& c = curve.poly[axis];
    return c[0] + t * (c[1] + t * (c[2] + t * c[3]));
  };
  // Change of bias from 25 °C, fitted against the truth b(T) − b(25) = Σ c_i ΔT^i.
  for (int g = 0; g < 3; ++g) {
    double worst = 0, range = 0;
    for (double t = -15; t <= 45; t += 5) {
      const double dT = t - 25.0;
      const auto& p = temp.gyro_bias_poly;
      const double truth = dT * (p[0][g] + dT * (p[1][g] + dT * p[2][g]));
      worst = std::max(worst, std::abs((fitted(3 + g, t) - fitted(3 + g, 25.0)) - truth));
      range = std::max(range, std::abs(truth));
    }
    EXPECT_LT(worst, 0.03 * range) << "gyro axis " << g << ": range " << range;
  }
}

}  // namespace

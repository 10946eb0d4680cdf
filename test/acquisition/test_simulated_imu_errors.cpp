// The simulator's error model against independent computations: the static accelerometer mean is
// (T K)⁻¹ g_S + b, the gyro bias follows its temperature polynomial, readings saturate at the
// range and sit on the LSB grid, and the presets carry the datasheet / thesis noise.
#include "acquisition/simulated_imu.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace forearm;

namespace {

constexpr double kDeg = kPi / 180.0;

TEST(SimulatedImuErrors, StaticAccelerometerMeanIsTheInverseModelOfGravity) {
  SimulatedImuSettings s;
  s.rate_hz = 200;
  s.seed = 5;
  apply_imu_preset(s, "bmx055");
  s.quantize = false;  // keep the mean free of rounding
  const Quat q_nb = axis_angle(Vec3(1, -2, 0.5), 1.1);
  s.motion = static_motion(q_nb, 0.0);
  SimulatedImu imu(s);
  const int n = 20000;  // 100 s: the mean's noise is 1.5e-3·√200/√n ≈ 1.5e-4 m/s²
  Vec3 mean = Vec3::Zero();
  for (int k = 0; k < n; ++k) mean += imu.sample(k).accel_m_s2;
  mean /= n;
  // Gravity in S written out: the sensor's z is N z seen through q_NS = q_NB q_BS.
  const Mat3 r_ns = (q_nb * s.q_sb.conjugate()).toRotationMatrix();
  const Vec3 g_s = r_ns.transpose() * Vec3(0, 0, s.g);
  const Mat3 tk = s.errors.accel.misalignment * s.errors.accel.scale.asDiagonal();
  const Vec3 expected = tk.inverse() * g_s + s.errors.accel.bias;
  EXPECT_LT((mean - expected).cwiseAbs().maxCoeff(), 6e-4)
      << mean.transpose() << " vs " << expected.transpose();
  // …and it is far from the ideal reading, so the check has teeth.
  EXPECT_GT((expected - g_s).norm(), 0.05);
}

TEST(SimulatedImuErrors, PresetParametersAreInTheirRanges) {
  for (uint64_t seed : {1, 2, 3}) {
    const ImuErrorSettings e = imu_preset("bmx055", seed);
    for (int i = 0; i < 3; ++i) {
      EXPECT_GE(e.accel.scale[i], 0.97);
      EXPECT_LE(e.accel.scale[i], 1.03);
      EXPECT_LE(std::abs(e.gyro.bias[i]), 0.5 * kDeg);
      EXPECT_NEAR(e.gyro_noise[i].white_density, 0.014 * kDeg, 1e-15);
      EXPECT_NEAR(e.accel_noise[i].white_density, 150e-6 * kStandardGravity, 1e-15);
    }
    // Misalignment angles of 0.5–2°: every off-diagonal entry of T_a above the diagonal.
    for (auto [r, c] : {std::pair{0, 1}, {0, 2}, {1, 2}}) {
      EXPECT_GE(std::abs(e.accel.misalignment(r, c)), 0.5 * kDeg);
      EXPECT_LE(std::abs(e.accel.misalignment(r, c)), 2.0 * kDeg);
    }
    EXPECT_EQ(e.accel.misalignment(1, 0), 0.0);  // upper triangular (eq. 3.4)
  }
  const ImuErrorSettings t = imu_preset("thesis", 1);
  EXPECT_NEAR(t.gyro_noise[1].white_density, 0.007 * kDeg, 1e-15);
  EXPECT_NEAR(t.accel_noise[2].white_density, 4.9e-4, 1e-15);
  EXPECT_THROW(imu_preset("mpu6050", 1), std::invalid_argument);
  EXPECT_EQ(imu_preset("ideal", 1).gyro.bias, Vec3::Zero());
}

TEST(SimulatedImuErrors, GyroBiasFollowsTheTemperaturePolynomial) {
  SimulatedImuSettings s;
  s.rate_hz = 100;
  auto& t = s.errors.temperature;
  t.profile = TemperatureSettings::Profile::kChamber;
  t.reference_c = 20.0;
  t.lag_s = 60.0;
  t.gyro_bias_poly = {Vec3(1e-3, -2e-4, 0), Vec3(2e-5, 0, 1e-5), Vec3(-3e-7, 1e-7, 0)};
  SimulatedImu imu(s);
  ImuTruth truth;
  double worst = 0;
  // 40 minutes of the chamber cycle at 100 Hz; compare every 10 s.
  for (int64_t k = 0; k < 240000; ++k) {
    const ImuSample x = imu.sample(k, &truth);
    if (k % 1000 != 0) continue;
    const double dT = truth.temperature_c - 20.0;
    for (int i = 0; i < 3; ++i) {
      const double expected = t.gyro_bias_poly[0][i] * dT + t.gyro_bias_poly[1][i] * dT * dT +
                              t.gyro_bias_poly[2][i] * dT * dT * dT;
      worst = std::max(worst, std::abs(x.gyro_rad_s[i] - expected));
      EXPECT_NEAR(truth.gyro_bias_rad_s[i], expected, 1e-15);
    }
  }
  EXPECT_LT(worst, 1e-12);
  // The chip followed the chamber: after 40 min the set-point is at 50 °C (from 20 at 1 °C/min).
  EXPECT_NEAR(chamber_temperature_c(40 * 60.0), 50.0, 1e-12);
  EXPECT_GT(truth.temperature_c, 45.0);
}

TEST(SimulatedImuErrors, ChamberProfileHasTheThesisShape) {
  EXPECT_DOUBLE_EQ(chamber_temperature_c(0), 20.0);
  EXPECT_DOUBLE_EQ(chamber_temperature_c(30 * 60), 50.0);
  EXPECT_DOUBLE_EQ(chamber_temperature_c(89 * 60), 50.0);   // 1 h hold
  EXPECT_DOUBLE_EQ(chamber_temperature_c(125 * 60), 15.0);  // falling at 1 °C/min
  EXPECT_DOUBLE_EQ(chamber_temperature_c(200 * 60), -20.0);
  EXPECT_DOUBLE_EQ(chamber_temperature_c(260 * 60 + 10 * 60), 30.0);  // second cycle
  EXPECT_DOUBLE_EQ(chamber_temperature_c(800 * 60), 20.0);            // after three cycles
}

TEST(SimulatedImuErrors, ReadingsSaturateAtTheRangeAndSitOnTheLsbGrid) {
  SimulatedImuSettings s;
  s.rate_hz = 1000;
  s.quantize = true;
  s.saturate = true;
  s.gyro_range = {deg_to_rad(125.0), 16};
  s.accel_range = {2.0 * kStandardGravity, 12};
  // 360° about z in 0.5 s: a peak of 1.875 × 720 °/s, far beyond ±125 °/s.
  s.motion.keyframes = {{0.0, 0, 0, 0}, {0.5, 2 * kPi, 0, 0}};
  s.motion.q_nb0 = rot_x(0.3);
  SimulatedImu imu(s);
  ImuTruth truth;
  bool saw_saturation = false;
  for (int64_t k = 0; k < 600; ++k) {
    const ImuSample x = imu.sample(k, &truth);
    for (int i = 0; i < 3; ++i) {
      EXPECT_LE(std::abs(x.gyro_rad_s[i]), deg_to_rad(125.0) + 1e-12);
      const double counts = x.gyro_rad_s[i] / s.gyro_range.lsb();
      EXPECT_NEAR(counts, std::round(counts), 1e-6);
      const double acounts = x.accel_m_s2[i] / s.accel_range.lsb();
      EXPECT_NEAR(acounts, std::round(acounts), 1e-6);
    }
    if (truth.gyro_saturated) {
      saw_saturation = true;
      EXPECT_NEAR(std::abs(x.gyro_rad_s.z()), deg_to_rad(125.0), s.gyro_range.lsb());
    }
  }
  EXPECT_TRUE(saw_saturation);
  EXPECT_NEAR(s.gyro_range.lsb(), deg_to_rad(250.0) / 65536, 1e-18);
}

TEST(SimulatedImuErrors, TremorHasTheConfiguredPeakRateAndAcceleration) {
  SimulatedImuSettings s;
  s.rate_hz = 1000;
  s.tremor.rate_amplitude_rad_s = deg_to_rad(1.7);
  s.tremor.accel_amplitude_m_s2 = 0.05;
  SimulatedImu imu(s);
  ImuTruth truth;
  double peak_rate = 0, peak_accel = 0;
  for (int64_t k = 0; k < 20000; ++k) {
    const ImuSample x = imu.sample(k, &truth);
    peak_rate = std::max(peak_rate, x.gyro_rad_s.norm());
    const Vec3 gravity_s = truth.q_ns.conjugate() * Vec3(0, 0, kStandardGravity);
    peak_accel = std::max(peak_accel, (x.accel_m_s2 - gravity_s).norm());
  }
  EXPECT_LE(peak_rate, deg_to_rad(1.7) * 1.001);
  EXPECT_GT(peak_rate, deg_to_rad(1.7) * 0.5);
  EXPECT_LE(peak_accel, 0.05 * 1.001);
  EXPECT_GT(peak_accel, 0.05 * 0.5);
}

TEST(SimulatedImuErrors, TimestampJitterIsCentredOnTheNominalTime) {
  SimulatedImuSettings s;
  s.rate_hz = 500;
  s.timestamp_jitter_us = 20.0;
  SimulatedImu imu(s);
  double sum = 0, sum2 = 0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const double e = double(imu.sample(k).device_time_us) - k * 2000.0;
    sum += e;
    sum2 += e * e;
  }
  EXPECT_NEAR(sum / n, 0.0, 1.0);
  EXPECT_NEAR(std::sqrt(sum2 / n), 20.0, 1.0);
}

}  // namespace

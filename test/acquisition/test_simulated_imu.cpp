// The simulated IMU reads what physics says it must: gravity at rest, the mounted body rate,
// white noise of the configured density, and the same stream for the same seed.
#include "acquisition/simulated_imu.hpp"
#include "orientation/orientation_integration.hpp"

#include <algorithm>

#include <gtest/gtest.h>

#include <cmath>

using namespace forearm;

namespace {

TEST(SimulatedImu, AtRestReadsPlusGOnTheUpAxis) {
  SimulatedImuSettings s;
  s.q_sb = rot_x(kPi / 2);  // sensor rolled 90° on the forearm
  s.g = 9.81;
  SimulatedImu imu(s);
  const ImuSample sample = imu.sample(10);
  // N z (up) in S: q_NS* (0,0,1) with q_NS = q_SB* → up = q_SB (0,0,1) = −y for rot_x(90°).
  EXPECT_NEAR((sample.accel_m_s2 - Vec3(0, -9.81, 0)).norm(), 0.0, 1e-12);
  EXPECT_LT(sample.gyro_rad_s.norm(), 1e-15);
  EXPECT_EQ(sample.device_time_us, 100000);
}

TEST(SimulatedImu, GyroReadsTheForearmRateInSensorCoordinates) {
  SimulatedImuSettings s;
  s.q_sb = rot_z(kPi / 2);
  s.motion.keyframes = {{0.0, 0, 0, 0}, {1.0, 0, 0, 1.0}};  // roll about B x
  SimulatedImu imu(s);
  ImuTruth truth;
  const ImuSample sample = imu.sample(50, &truth);
  // B x is S y under a 90° yaw of the mount. The reading is the mean rate over the sample
  // period (0.49 s, 0.5 s]: the minimum-jerk roll angle s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ rad differenced.
  auto roll = [](double tau) { return tau * tau * tau * (10 - 15 * tau + 6 * tau * tau); };
  EXPECT_NEAR(sample.gyro_rad_s.x(), 0.0, 1e-12);
  EXPECT_NEAR(sample.gyro_rad_s.y(), (roll(0.5) - roll(0.49)) / 0.01, 1e-12);
  EXPECT_NEAR(sample.gyro_rad_s.z(), 0.0, 1e-12);
  // The truth has the instantaneous rate, which peaks at 1.875 rad/s mid-way.
  EXPECT_NEAR(truth.omega_s_rad_s.y(), 1.875, 1e-12);
  EXPECT_NEAR(truth.omega_s_rad_s.x(), 0.0, 1e-12);
}

TEST(SimulatedImu, WhiteNoiseHasTheConfiguredDensity) {
  SimulatedImuSettings s;
  s.rate_hz = 400;
  for (int i = 0; i < 3; ++i) {
    s.errors.gyro_noise[i].white_density = 0.002;
    s.errors.accel_noise[i].white_density = 0.01;
  }
  SimulatedImu imu(s);
  const int n = 40000;
  double sum2g = 0, sum2a = 0;
  for (int k = 0; k < n; ++k) {
    const ImuSample x = imu.sample(k);
    sum2g += x.gyro_rad_s.squaredNorm();
    sum2a += (x.accel_m_s2 - Vec3(0, 0, kStandardGravity)).squaredNorm();
  }
  // σ per sample = density·√rate; the estimate from 3n values is good to about 1 %.
  EXPECT_NEAR(std::sqrt(sum2g / (3 * n)), 0.002 * 20, 0.002 * 20 * 0.03);
  EXPECT_NEAR(std::sqrt(sum2a / (3 * n)), 0.01 * 20, 0.01 * 20 * 0.03);
}

TEST(SimulatedImu, SameSeedSameStream) {
  SimulatedImuSettings s;
  s.errors.gyro_noise[0].white_density = 0.01;
  SimulatedImu a(s), b(s);
  s.seed = 2;
  SimulatedImu c(s);
  for (int k = 0; k < 5; ++k) {
    const Vec3 ga = a.sample(k).gyro_rad_s;
    EXPECT_EQ(ga, b.sample(k).gyro_rad_s);
    EXPECT_NE(ga, c.sample(k).gyro_rad_s);
  }
}

TEST(SimulatedImu, RejectsANonPositiveRate) {
  SimulatedImuSettings s;
  s.rate_hz = 0;
  EXPECT_THROW(SimulatedImu{s}, std::invalid_argument);
}

}  // namespace

namespace {
// Integrating the readings with the exact update reproduces the true orientation: the gyro
// reading is the rate that is constant over each sample period.
TEST(SimulatedImu, ExactIntegrationOfTheReadingsReproducesTheTruth) {
  SimulatedImuSettings s;
  s.rate_hz = 200;
  s.q_sb = axis_angle(Vec3(1, 2, 3), 0.9);
  s.motion = demo_motion_script(3.0, 0.5);
  SimulatedImu imu(s);
  ImuTruth truth;
  imu.sample(0, &truth);
  Quat q = truth.q_ns;
  double worst = 0;
  for (int k = 1; k <= 600; ++k) {
    const ImuSample x = imu.sample(k, &truth);
    q = integrate_exact(q, x.gyro_rad_s, 1.0 / s.rate_hz);
    worst = std::max(worst, angle_between(q, truth.q_ns));
  }
  EXPECT_LT(worst, 1e-9);
}

// With the sensor at a lever arm from a moving elbow, the specific force is the second
// derivative of the sensor's position in N (central differences of elbow + q_NB r_B, computed
// here from the script alone), turned into S, plus gravity; an ideal sensor reads exactly that.
TEST(SimulatedImu, SpecificForceAtALeverArmIsThePositionsSecondDerivativePlusGravity) {
  ForearmLikeSettings f;
  f.duration_s = 12.0;
  f.seed = 5;
  f.translation_range_m = 0.03;
  SimulatedImuSettings s;
  s.motion = forearm_like_motion(f);
  s.motion.q_nb0 = axis_angle(Vec3(2, 1, -1), 0.4);
  s.q_sb = axis_angle(Vec3(0.3, -1, 0.5), 0.8);
  s.lever_arm_b_m = Vec3(0.25, 0.02, -0.03);
  SimulatedImu imu(s);
  auto position = [&](double t) {
    const ForearmState m = forearm_motion_at(s.motion, t);
    return Vec3(m.elbow_n_m + m.q_nb * s.lever_arm_b_m);
  };
  // Small enough that the jerk's step at a keyframe (minimum jerk is C² only) stays far below the
  // tolerance, large enough for rounding (ε·0.25 m / h² ≈ 3e-7 m/s²).
  const double h = 1e-5;
  double peak_linear = 0;
  for (int64_t k = 0; k <= 1200; ++k) {
    ImuTruth truth;
    const ImuSample x = imu.sample(k, &truth);
    const double t = double(k) / s.rate_hz;
    const Vec3 a_n = (position(t + h) - 2.0 * position(t) + position(t - h)) / (h * h);
    const Vec3 expected = truth.q_ns.conjugate() * (a_n + Vec3(0, 0, s.g));
    EXPECT_LT((truth.specific_force_s_m_s2 - expected).norm(), 2e-4) << "k=" << k;
    EXPECT_LT((x.accel_m_s2 - truth.specific_force_s_m_s2).norm(), 1e-12) << "k=" << k;
    peak_linear = std::max(peak_linear, a_n.norm());
  }
  EXPECT_GT(peak_linear, 2.0);  // m/s²: tangential and centripetal parts were there to check
}

// At the rotation centre (lever arm 0, elbow still) the accelerometer reads gravity alone while
// the forearm turns.
TEST(SimulatedImu, AtTheRotationCentreOnlyGravityIsRead) {
  SimulatedImuSettings s;
  s.motion = demo_motion_script(4.0, 0.5);
  s.q_sb = axis_angle(Vec3(1, 2, 3), 0.9);
  s.lever_arm_b_m = Vec3::Zero();
  SimulatedImu imu(s);
  for (int64_t k = 0; k <= 400; ++k) {
    ImuTruth truth;
    imu.sample(k, &truth);
    EXPECT_NEAR((truth.specific_force_s_m_s2 - truth.q_ns.conjugate() * Vec3(0, 0, s.g)).norm(),
                0.0, 1e-12);
  }
}

}  // namespace

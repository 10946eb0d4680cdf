// Drift prediction and its verification on static records (thesis §5.2 eq. 5.4–5.5, §6.1.2,
// §6.2.3), and the position error propagation of §6.2.3 against the small-angle closed form.
// Pure white noise of known density: the 5-s-bin spread must match the prediction including
// the bias-bin error (√2 × eq. 5.4 at the end of the bin), to the statistical error of 500 streams.

#include "noise/drift_prediction.hpp"
#include "noise/drift_verification.hpp"
#include "noise/noise_processes.hpp"
#include "noise/position_error.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace forearm;

namespace {

std::vector<Vec3> white_record(double density, double offset_z, int64_t n, double rate,
                               uint64_t seed) {
  NoiseRng rng = make_noise_rng(seed);
  const double sigma = density * std::sqrt(rate);
  std::vector<Vec3> x(n);
  for (auto& v : x)
    v = Vec3(sigma * next_normal(rng), sigma * next_normal(rng),
             offset_z + sigma * next_normal(rng));
  return x;
}

}  // namespace

TEST(DriftPrediction, ClosedForms) {
  EXPECT_DOUBLE_EQ(predicted_angle_std(2.0, 4.0), 4.0);
  EXPECT_DOUBLE_EQ(predicted_position_std(3.0, 4.0), 3.0 * 8.0 / std::sqrt(3.0));
  EXPECT_NEAR(predicted_rw_std_with_bias_bin(1.0, 5.0, 5.0) / predicted_angle_std(1.0, 5.0),
              std::sqrt(2.0), 1e-12);
}

TEST(DriftVerification, GyroWhiteNoiseMatchesPredictionWithBiasBin) {
  const double rate = 100, arw = 1e-3;
  DriftVerificationSettings s;  // 5 s, 500 streams, preceding bin
  const auto gyro = white_record(arw, 0.02, 501 * 500, rate, 1);
  const DriftSpread d = verify_angle_drift(gyro, rate, s);
  ASSERT_EQ(d.end.size(), 500u);
  ASSERT_EQ(d.t_s.size(), 500u);
  EXPECT_NEAR(d.t_s.back(), 5.0, 1e-12);
  for (int a = 0; a < 3; ++a) {
    const double pred = predicted_rw_std_with_bias_bin(arw, 5.0, 5.0);
    EXPECT_NEAR(d.std[a].back() / pred, 1.0, 0.1) << a;  // σ of a std over 500 streams ≈ 3 %
    EXPECT_NEAR(d.std[a].back() / predicted_angle_std(arw, 5.0), std::sqrt(2.0), 0.15) << a;
  }
}

TEST(DriftVerification, SharedFirstBinLeavesOnlyTheRandomWalkSpread) {
  const double rate = 100, arw = 1e-3;
  DriftVerificationSettings s;
  s.bias = BiasBin::kFirst;
  const auto gyro = white_record(arw, 0.0, 501 * 500, rate, 2);
  const DriftSpread d = verify_angle_drift(gyro, rate, s);
  for (int a = 0; a < 3; ++a)
    EXPECT_NEAR(d.std[a].back() / predicted_angle_std(arw, 5.0), 1.0, 0.1) << a;
}

TEST(DriftVerification, AccelerometerVelocityAndPositionIncludingGravityOffset) {
  const double rate = 100, vrw = 2e-3;
  DriftVerificationSettings s;
  s.bins = 400;
  const auto accel = white_record(vrw, kStandardGravity, 401 * 500, rate, 3);
  const auto d = verify_velocity_position_drift(accel, rate, s);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(d.velocity_m_s.std[a].back() / predicted_rw_std_with_bias_bin(vrw, 5.0, 5.0), 1.0,
                0.1)
        << a;
    EXPECT_NEAR(d.position_m.std[a].back() / predicted_position_std_with_bias_bin(vrw, 5.0, 5.0),
                1.0, 0.12)
        << a;
  }
}

TEST(DriftVerification, TooShortRecordIsAnError) {
  DriftVerificationSettings s;
  EXPECT_THROW(verify_angle_drift(white_record(1e-3, 0, 1000, 100, 1), 100, s),
               std::invalid_argument);
}

TEST(PositionTracking, StaticNoiselessSensorStaysPut) {
  PositionState st;
  for (int k = 0; k < 500; ++k)
    position_step(st, Vec3::Zero(), Vec3(0, 0, kStandardGravity), 0.01, kStandardGravity);
  EXPECT_LT(st.s_m.norm(), 1e-12);
  // a constant 0.1 m/s² along x: s = a·t²/2 up to the forward-Euler offset of eq. 5.11
  PositionState p;
  for (int k = 0; k < 500; ++k)
    position_step(p, Vec3::Zero(), Vec3(0.1, 0, kStandardGravity), 0.01, kStandardGravity);
  EXPECT_NEAR(p.s_m.x(), 0.1 * 499 * 500 / 2 * 1e-4, 1e-12);
}

TEST(PositionTracking, ErrorPropagationMatchesSmallAngleClosedForm) {
  PositionErrorSettings s;
  s.arw_rad_per_sqrt_s = Vec3(8.7e-5, 1.2e-4, 6.5e-5);
  s.vrw_m_s_per_sqrt_s = Vec3(8.5e-5, 1.3e-4, 4.9e-4);
  s.runs = 1500;
  const auto r = simulate_position_error(s);
  ASSERT_EQ(r.example_paths_m.size(), 3u);
  ASSERT_EQ(r.example_paths_m[0].size(), 500u);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(r.std_end_m[a] / r.predicted_std_end_m[a], 1.0, 0.08) << a;  // σ of a std ≈ 1.8 %
    EXPECT_DOUBLE_EQ(r.two_sigma_end_m[a], 2 * r.std_end_m[a]);
  }
  // the gyro (tilt) term dominates horizontally, as in the thesis' Fig. 6.11
  EXPECT_GT(r.std_end_m.x(), 3 * predicted_position_std(s.vrw_m_s_per_sqrt_s.x(), 5.0));
}

// The accelerometer-aided filters (Madgwick, Mahony, EKF) against the simulator's independent
// ground truth: convergence of roll and pitch from a wrong start, static and moving; the bias
// of Mahony and the EKF; the adaptive weight against a large linear acceleration; and the
// selection point's names.
#include "orientation/orientation_estimator.hpp"
#include "support/orientation_sim_data.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace forearm;

namespace {

// Angle between the estimated and the true up direction in S: the roll/pitch error, blind to
// heading (which a gravity reference cannot observe).
double tilt_error_deg(const Quat& q_est, const Quat& q_true) {
  return rad_to_deg(
      std::acos(std::clamp(up_in_sensor(q_est).dot(up_in_sensor(q_true)), -1.0, 1.0)));
}

const Integrator kAided[] = {Integrator::kMadgwick, Integrator::kMahony, Integrator::kEkf};

// Runs `kind` over the record from a start `wrong` away from the truth (rotated about a
// horizontal axis of N); returns the worst tilt error over the last `last_s` seconds.
double worst_tilt_after(Integrator kind, OrientationEstimatorSettings s, const test::SimRecord& r,
                        const Quat& wrong, double last_s,
                        OrientationEstimatorState* out = nullptr) {
  OrientationEstimatorState st;
  orientation_restart(kind, s, st, r.samples[0]);
  set_orientation(s, st, wrong * r.truth[0].q_ns);
  double worst = 0;
  const size_t from = r.samples.size() - size_t(last_s * r.rate_hz);
  for (size_t k = 1; k < r.samples.size(); ++k) {
    orientation_step(kind, s, st, r.samples[k], 1.0 / r.rate_hz);
    if (k >= from) worst = std::max(worst, tilt_error_deg(st.q, r.truth[k].q_ns));
  }
  if (out) *out = st;
  return worst;
}

TEST(OrientationFilters, RollAndPitchConvergeFromAWrongStartAtRest) {
  const test::SimRecord r = test::record(
      test::calibrated_sim("bmx055", 3, static_motion(rot_y(0.4) * rot_x(-0.3), 90.0)), 90.0);
  const Quat wrong = axis_angle(Vec3(1, 1, 0), deg_to_rad(60.0));
  for (Integrator kind : kAided) {
    OrientationEstimatorSettings s;
    const double worst = worst_tilt_after(kind, s, r, wrong, 10.0);
    std::printf("%s: tilt error in the last 10 s %.4f deg (start 60 deg)\n",
                integrator_name(kind).c_str(), worst);
    // Mahony's gains fade for errors below 2° (mahony.hpp, "Small errors"): the last of the error
    // goes with a time constant of 1/k_P,small = 33 s.
    EXPECT_LT(worst, kind == Integrator::kMahony ? 0.6 : 0.3) << integrator_name(kind);
  }
  // The gyro alone keeps the wrong start: the convergence is the accelerometer's doing.
  EXPECT_GT(worst_tilt_after(Integrator::kExact, {}, r, wrong, 10.0), 55.0);
}

// The motion gate (accel_aiding.hpp) lets the accelerometer correct only in rests, about a fifth
// of forearm-like use: Madgwick's fixed-rate step (β = 0.033 rad/s) then needs some two minutes of
// motion to walk 45° back.
TEST(OrientationFilters, RollAndPitchConvergeFromAWrongStartWhileMoving) {
  const test::SimRecord r =
      test::record(test::calibrated_sim("bmx055", 4, test::human_forearm_motion(300.0, 4)), 300.0);
  const Quat wrong = axis_angle(Vec3(-1, 2, 0), deg_to_rad(45.0));
  for (Integrator kind : kAided) {
    OrientationEstimatorSettings s;
    const double worst = worst_tilt_after(kind, s, r, wrong, 30.0);
    std::printf("%s: moving, tilt error in the last 30 s %.4f deg (start 45 deg)\n",
                integrator_name(kind).c_str(), worst);
    EXPECT_LT(worst, kind == Integrator::kMahony ? 0.6 : 0.5) << integrator_name(kind);
  }
}

// A constant bias, no bias estimator: the filters' own bias terms must find it. Moving, so that
// every sensor axis is sometimes horizontal and its bias observable (ref. [33]).
TEST(OrientationFilters, MahonyAndEkfEstimateAConstantGyroBias) {
  SimulatedImuSettings sim =
      test::calibrated_sim("bmx055", 5, test::human_forearm_motion(600.0, 5), false);
  sim.errors.gyro.bias = Vec3(deg_to_rad(0.3), deg_to_rad(-0.4), deg_to_rad(0.5));
  const test::SimRecord r = test::record(sim, 600.0);
  for (Integrator kind : {Integrator::kMahony, Integrator::kEkf}) {
    OrientationEstimatorSettings s;
    s.bias.enabled = false;
    OrientationEstimatorState st;
    worst_tilt_after(kind, s, r, Quat::Identity(), 1.0, &st);
    const Vec3 err = st.bias_rad_s - sim.errors.gyro.bias;
    std::printf("%s: bias error (%.4f, %.4f, %.4f) deg/s\n", integrator_name(kind).c_str(),
                rad_to_deg(err.x()), rad_to_deg(err.y()), rad_to_deg(err.z()));
    // Mahony's bias converges with k_I / k_P (tens of seconds per observable direction), and
    // only in the rests the motion gate passes (accel_aiding.hpp), at k_I,small once the error is
    // below 2°: after 10 min within 0.07 °/s, 15 % of the bias. The EKF's, with its zero-rate
    // updates in the rests, is within 0.005 °/s.
    EXPECT_LT(rad_to_deg(err.cwiseAbs().maxCoeff()), kind == Integrator::kEkf ? 0.005 : 0.07)
        << integrator_name(kind);
  }
}

// 2 s of 5 m/s² horizontal acceleration at rest (|a| ≈ 11 m/s², 12 % off g): with the adaptive
// weight the tilt stays; with the weight forced to 1 it is pulled towards the false vertical.
TEST(OrientationFilters, AdaptiveWeightIgnoresALargeLinearAcceleration) {
  const Quat q_true = rot_x(0.3) * rot_y(-0.2);
  auto run = [&](Integrator kind, const AccelWeightSettings& w) {
    OrientationEstimatorSettings s;
    s.bias.enabled = false;
    s.madgwick.accel = s.mahony.accel = s.ekf.accel = w;
    OrientationEstimatorState st;
    ImuSample x;
    x.accel_m_s2 = q_true.conjugate() * Vec3(0, 0, kStandardGravity);
    orientation_restart(kind, s, st, x);
    double worst = 0;
    for (int k = 1; k <= 600; ++k) {
      x.device_time_us = k * 10000;
      const bool pushed = k > 200 && k <= 400;
      x.accel_m_s2 = q_true.conjugate() * Vec3(pushed ? 5.0 : 0.0, 0, kStandardGravity);
      orientation_step(kind, s, st, x, 0.01);
      worst = std::max(worst, tilt_error_deg(st.q, q_true));
    }
    return worst;
  };
  AccelWeightSettings always;
  always.full_within = always.zero_beyond = 1e9;
  for (Integrator kind : kAided) {
    const double adaptive = run(kind, AccelWeightSettings{}), trusting = run(kind, always);
    std::printf("%s: worst tilt error %.5f deg adaptive, %.3f deg always trusting\n",
                integrator_name(kind).c_str(), adaptive, trusting);
    EXPECT_LT(adaptive, 1e-6) << integrator_name(kind);
    EXPECT_GT(trusting, 1.0) << integrator_name(kind);
  }
  EXPECT_DOUBLE_EQ(accel_weight({}, kStandardGravity * 1.02), 1.0);
  EXPECT_DOUBLE_EQ(accel_weight({}, kStandardGravity * 0.85), 0.0);
  EXPECT_NEAR(accel_weight({}, kStandardGravity * 1.065), 0.5, 1e-9);
}

// At rest and with the sensor's own noise the EKF's heading must not wander (an EKF whose
// heading variance grows takes spurious heading information from the accelerometer).
TEST(OrientationFilters, EkfHeadingStaysPutAtRest) {
  const test::SimRecord r =
      test::record(test::calibrated_sim("bmx055", 6, static_motion(rot_x(0.5), 30.0)), 30.0);
  OrientationEstimatorSettings s;
  OrientationEstimatorState st;
  const Quat q0 = orientation_restart(Integrator::kEkf, s, st, r.samples[0]);
  double worst = 0;
  for (size_t k = 1; k < r.samples.size(); ++k) {
    orientation_step(Integrator::kEkf, s, st, r.samples[k], 0.01);
    if (k > 100) worst = std::max(worst, rad_to_deg(angle_between(st.q, q0)));
  }
  std::printf("ekf at rest: worst change %.4f deg over 30 s\n", worst);
  EXPECT_LT(worst, 0.2);  // ARW·√30 s ≈ 0.08° per axis; the start tilt from one noisy sample
}

TEST(OrientationFilters, EverySelectableNameRoundTrips) {
  for (const char* name : {"euler", "exact", "madgwick", "mahony", "ekf"}) {
    EXPECT_EQ(integrator_name(parse_integrator(name)), name);
  }
  EXPECT_THROW(parse_integrator("kalman"), std::invalid_argument);
}

}  // namespace

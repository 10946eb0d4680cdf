// The accelerometer-aided filters (Madgwick, Mahony, EKF) against the simulator's independent
// ground truth: convergence of roll and pitch from a wrong start, static and moving; the bias
// of Mahony and the EKF; the adaptive weight against a large linear acceleration; and the
// selection point's names.
#include "orientation/orientation_estimator.hpp"
#include "support/orientation_sim_data.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

using namespace forearm;

namespace {

// Angle between the estimated and the true up direction in S: the roll/pitch error, blind to
// heading (which a gravity reference cannot observe).
double tilt_error_deg(const Quat& q_est, const Quat& q_true) {
  return rad_to_deg(
      std::acos(std::clamp(up_in_sensor(q_est).dot(up_in_sensor(q_true)), -1.0, 1.0)));
}

const Filter kAided[] = {Filter::kMadgwick, Filter::kMahony, Filter::kEkf};

// Runs `kind` over the record from a start `wrong` away from the truth (rotated about a
// horizontal axis of N); returns the worst tilt error over the last `last_s` seconds.
double worst_tilt_after(Filter kind, OrientationEstimatorSettings s, const test::SimRecord& r,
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
  for (Filter kind : kAided) {
    OrientationEstimatorSettings s;
    const double worst = worst_tilt_after(kind, s, r, wrong, 10.0);
    std::printf("%s: tilt error in the last 10 s %.4f deg (start 60 deg)\n",
                filter_name(kind).c_str(), worst);
    // Mahony's gains fade for errors below 2° (mahony.hpp, "Small errors"): the last of the error
    // goes with a time constant of 1/k_P,small = 33 s.
    EXPECT_LT(worst, kind == Filter::kMahony ? 0.6 : 0.3) << filter_name(kind);
  }
  // The gyro alone keeps the wrong start: the convergence is the accelerometer's doing.
  EXPECT_GT(worst_tilt_after(Filter::kExact, {}, r, wrong, 10.0), 55.0);
}

// The motion gate (accel_aiding.hpp) lets the accelerometer correct only in rests, about a fifth
// of forearm-like use: Madgwick's fixed-rate step (β = 0.033 rad/s) then needs some two minutes of
// motion to walk 45° back.
TEST(OrientationFilters, RollAndPitchConvergeFromAWrongStartWhileMoving) {
  const test::SimRecord r =
      test::record(test::calibrated_sim("bmx055", 4, test::human_forearm_motion(300.0, 4)), 300.0);
  const Quat wrong = axis_angle(Vec3(-1, 2, 0), deg_to_rad(45.0));
  for (Filter kind : kAided) {
    OrientationEstimatorSettings s;
    const double worst = worst_tilt_after(kind, s, r, wrong, 30.0);
    std::printf("%s: moving, tilt error in the last 30 s %.4f deg (start 45 deg)\n",
                filter_name(kind).c_str(), worst);
    EXPECT_LT(worst, kind == Filter::kMahony ? 0.6 : 0.5) << filter_name(kind);
  }
}

// A constant bias, no bias estimator: the filters' own bias terms must find it. Moving, so that
// every sensor axis is sometimes horizontal and its bias observable (ref. [33]).
TEST(OrientationFilters, MahonyAndEkfEstimateAConstantGyroBias) {
  SimulatedImuSettings sim =
      test::calibrated_sim("bmx055", 5, test::human_forearm_motion(600.0, 5), false);
  sim.errors.gyro.bias = Vec3(deg_to_rad(0.3), deg_to_rad(-0.4), deg_to_rad(0.5));
  const test::SimRecord r = test::record(sim, 600.0);
  for (Filter kind : {Filter::kMahony, Filter::kEkf}) {
    OrientationEstimatorSettings s;
    s.bias.enabled = false;
    OrientationEstimatorState st;
    worst_tilt_after(kind, s, r, Quat::Identity(), 1.0, &st);
    const Vec3 err = st.bias_rad_s - sim.errors.gyro.bias;
    std::printf("%s: bias error (%.4f, %.4f, %.4f) deg/s\n", filter_name(kind).c_str(),
                rad_to_deg(err.x()), rad_to_deg(err.y()), rad_to_deg(err.z()));
    // Mahony's bias converges with k_I / k_P (tens of seconds per observable direction), and
    // only in the rests the motion gate passes (accel_aiding.hpp), at k_I,small once the error is
    // below 2°: after 10 min within 0.07 °/s, 15 % of the bias. The EKF's, with its zero-rate
    // updates in the rests, is within 0.005 °/s.
    EXPECT_LT(rad_to_deg(err.cwiseAbs().maxCoeff()), kind == Filter::kEkf ? 0.005 : 0.07)
        << filter_name(kind);
  }
}

// 2 s of 5 m/s² horizontal acceleration at rest (|a| ≈ 11 m/s², 12 % off g): with the adaptive
// weight the tilt stays; with the weight forced to 1 it is pulled towards the false vertical.
TEST(OrientationFilters, AdaptiveWeightIgnoresALargeLinearAcceleration) {
  const Quat q_true = rot_x(0.3) * rot_y(-0.2);
  auto run = [&](Filter kind, const AccelWeightSettings& w) {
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
  for (Filter kind : kAided) {
    const double adaptive = run(kind, AccelWeightSettings{}), trusting = run(kind, always);
    std::printf("%s: worst tilt error %.5f deg adaptive, %.3f deg always trusting\n",
                filter_name(kind).c_str(), adaptive, trusting);
    EXPECT_LT(adaptive, 1e-6) << filter_name(kind);
    EXPECT_GT(trusting, 1.0) << filter_name(kind);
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
  const Quat q0 = orientation_restart(Filter::kEkf, s, st, r.samples[0]);
  double worst = 0;
  for (size_t k = 1; k < r.samples.size(); ++k) {
    orientation_step(Filter::kEkf, s, st, r.samples[k], 0.01);
    if (k > 100) worst = std::max(worst, rad_to_deg(angle_between(st.q, q0)));
  }
  std::printf("ekf at rest: worst change %.4f deg over 30 s\n", worst);
  EXPECT_LT(worst, 0.2);  // ARW·√30 s ≈ 0.08° per axis; the start tilt from one noisy sample
}

TEST(OrientationFilters, EverySelectableNameRoundTrips) {
  for (const char* name : {"euler", "exact", "madgwick", "mahony", "ekf"}) {
    EXPECT_EQ(filter_name(parse_filter(name)), name);
  }
  EXPECT_THROW(parse_filter("kalman"), std::invalid_argument);
}

// One Madgwick step against the paper computed another way: the gradient of the cost
// ½|q* ⊗ (0, e_z) ⊗ q − a/|a||² by central differences over q's four components (not the
// closed-form Jacobian of madgwick.hpp), a step of β·dt along it from the gyro prediction,
// renormalised; the motion gate open (the sensor still for longer than its hold) and |a| = g,
// so that the weight is 1. A wrong term of the closed form moves the result by ≫ 1e-9.
TEST(OrientationFilters, MadgwickStepIsTheGradientStepOfItsCost) {
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  // q* ⊗ (0, e_z) ⊗ q for q = (w, x, y, z), in ref. [38] eq. 25's form.
  const auto up = [](const Eigen::Vector4d& c) {
    return Vec3(2.0 * (c[1] * c[3] - c[0] * c[2]), 2.0 * (c[2] * c[3] + c[0] * c[1]),
                1.0 - 2.0 * (c[1] * c[1] + c[2] * c[2]));
  };
  double worst = 0.0;
  for (int k = 0; k < 200; ++k) {
    MadgwickSettings s;
    s.beta = 0.05 + 0.5 * std::abs(n(rng));
    s.small_gradient = 1e-9;  // the full step length at any gradient
    MadgwickState st;
    st.q = Quat(n(rng), n(rng), n(rng), n(rng)).normalized();
    st.gate.quiet_s = 1.0;  // still for a second: the gate is open
    const Vec3 gyro = 0.01 * Vec3(n(rng), n(rng), n(rng));
    const Vec3 accel = Vec3(n(rng), n(rng), n(rng) + 3.0).normalized() * s.accel.g;
    st.gate.accel_mean = accel;
    const double dt = 0.01;
    const Quat predicted = st.q * rotation_step(gyro, dt);
    const Eigen::Vector4d c(predicted.w(), predicted.x(), predicted.y(), predicted.z());
    const Vec3 v = accel.normalized();
    Eigen::Vector4d grad;
    for (int i = 0; i < 4; ++i) {
      const double h = 1e-6;
      Eigen::Vector4d p = c, m = c;
      p[i] += h;
      m[i] -= h;
      grad[i] = (0.5 * (up(p) - v).squaredNorm() - 0.5 * (up(m) - v).squaredNorm()) / (2.0 * h);
    }
    const Eigen::Vector4d expected = (c - s.beta * dt * grad.normalized()).normalized();
    ASSERT_GT(grad.norm(), 1e-3);  // away from the minimum, where the direction is defined
    madgwick_step(s, st, gyro, accel, dt);
    // The renormalisation only scales (a Newton step near 1): compare directions.
    const Eigen::Vector4d got =
        Eigen::Vector4d(st.q.w(), st.q.x(), st.q.y(), st.q.z()).normalized();
    worst = std::max(worst, (got - expected).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-9);
}

// One Mahony step the same way: the error e = v × v̂ from the predicted up computed as a rotation
// matrix's row (not up_in_sensor), the bias integral −k_I e dt, the correction a turn by k_P e dt.
TEST(OrientationFilters, MahonyStepIsTheComplementaryFilterStep) {
  std::mt19937 rng(4);
  std::normal_distribution<double> n(0.0, 1.0);
  double worst_q = 0.0, worst_b = 0.0;
  for (int k = 0; k < 200; ++k) {
    MahonySettings s;
    s.kp_small = s.kp;  // no fade: the textbook gains at every error
    s.ki_small = s.ki;
    s.integral_error_limit = 2.0;
    MahonyState st;
    st.q = Quat(n(rng), n(rng), n(rng), n(rng)).normalized();
    st.gate.quiet_s = 1.0;
    const Vec3 gyro = 0.01 * Vec3(n(rng), n(rng), n(rng));
    const Vec3 accel = Vec3(n(rng), n(rng), n(rng) + 3.0).normalized() * s.accel.g;
    st.gate.accel_mean = accel;
    const double dt = 0.01;
    const Quat predicted = st.q * rotation_step(gyro, dt);
    const Vec3 v_hat = predicted.toRotationMatrix().row(2).transpose();  // R_NS^T e_z
    const Vec3 e = accel.normalized().cross(v_hat);
    const Vec3 bias = (-s.ki * dt * e).cwiseMax(-s.max_bias_rad_s).cwiseMin(s.max_bias_rad_s);
    const Quat expected =
        (predicted * Quat(Eigen::AngleAxisd(s.kp * dt * e.norm(), e.normalized()))).normalized();
    mahony_step(s, st, gyro, accel, dt);
    worst_q = std::max(worst_q, st.q.angularDistance(expected));
    worst_b = std::max(worst_b, (st.bias_rad_s - bias).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst_q, 1e-7);  // the step's first-order turn against the exact one: (k_P e dt)²
  EXPECT_LT(worst_b, 1e-15);
}

}  // namespace

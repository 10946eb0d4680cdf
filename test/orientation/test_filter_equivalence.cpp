// The optimised Madgwick and Mahony steps (src/core/orientation/madgwick.hpp, mahony.hpp, scheduled
// for their dependency chains) against their textbook forms beside them in the same headers (the
// equations in the order they read): the same results up to floating-point rounding, step by
// step from random states and over long runs, including the paths a benchmark never takes (the
// accelerometer weight's fade and zero, |a| = 0, NaN readings, fast rotations beyond the series,
// large gains whose corrected norm needs the full renormalisation, the bias clamp).
#include "orientation/accel_aiding.hpp"
#include "orientation/madgwick.hpp"
#include "orientation/mahony.hpp"
#include "orientation/orientation_integration.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

using namespace forearm;

namespace {

struct Input {
  Vec3 gyro, accel;
  double dt;
};

// Rates up to ~10 rad/s, and with dt up to 50 ms a rotation step beyond the series' range
// (|ω| dt / 2 ≥ 0.25); readings of every kind for the adaptive weight.
Input random_input(std::mt19937& rng, bool long_steps) {
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Input in;
  in.gyro = Vec3(n(rng), n(rng), n(rng)) * (u(rng) < 0.1 ? 6.0 : 1.5);
  in.dt = long_steps ? 0.001 + 0.05 * u(rng) : 0.01;
  const Vec3 dir = Vec3(0.4 * n(rng), 0.4 * n(rng), 1.0 + 0.2 * n(rng)).normalized();
  const double kind = u(rng);
  double magnitude = kStandardGravity * (1.0 + 0.02 * n(rng));  // mostly full weight
  if (kind < 0.15)
    magnitude =
        kStandardGravity * (1.0 + (u(rng) < 0.5 ? -1 : 1) * (0.03 + 0.07 * u(rng)));  // fade
  else if (kind < 0.22)
    magnitude = kStandardGravity * (1.2 + u(rng));  // ignored
  in.accel = dir * magnitude;
  if (kind > 0.98)
    in.accel = Vec3::Zero();
  else if (kind > 0.96)
    in.accel = Vec3(std::numeric_limits<double>::quiet_NaN(), 0.0, kStandardGravity);
  return in;
}

Quat random_unit(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Quat(n(rng), n(rng), n(rng), n(rng)).normalized();
}

// Same rotation (q and −q alike): the angle between them.
double angle(const Quat& a, const Quat& b) {
  return std::fabs(2.0 * std::asin(std::min(1.0, (a.inverse() * b).vec().norm())));
}

TEST(FilterEquivalence, AccelWeightIsTheBranchingOneExactly) {
  const AccelWeightSettings s;
  for (double r = 0.5; r < 1.5; r += 1e-4) {
    const double a = r * kStandardGravity;
    EXPECT_EQ(accel_weight(s, a), accel_weight_textbook(s, a)) << a;
  }
  AccelWeightSettings step;  // no fade: a step at full_within
  step.full_within = step.zero_beyond = 0.05;
  for (double r : {0.9, 0.96, 1.0, 1.04, 1.06})
    EXPECT_EQ(accel_weight(step, r * 9.8), accel_weight_textbook(step, r * 9.8));
  EXPECT_EQ(accel_weight(s, 0.0), 0.0);
  EXPECT_TRUE(std::isnan(accel_weight(s, std::numeric_limits<double>::quiet_NaN())));
}

TEST(FilterEquivalence, EstrinRotationStepIsTheHornerOneToRounding) {
  std::mt19937 rng(3);
  double worst = 0, worst_product = 0;
  for (int k = 0; k < 100000; ++k) {
    const Input in = random_input(rng, true);
    const Quat a = rotation_step(in.gyro, in.dt),
               b = rotation_step_estrin(in.gyro.x(), in.gyro.y(), in.gyro.z(), in.dt);
    worst = std::max(worst, (a.coeffs() - b.coeffs()).cwiseAbs().maxCoeff());
    // The product with the step in Mahony's form, c q + (sin a/a) (q ⊗ (0, ω dt/2)).
    const Quat q = random_unit(rng);
    const Quat p = rotate_by_step_estrin(q, in.gyro.x(), in.gyro.y(), in.gyro.z(), in.dt);
    worst_product = std::max(worst_product, ((q * a).coeffs() - p.coeffs()).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 4e-16);
  EXPECT_LT(worst_product, 1e-15);
}

// One step from a random unit state, for every kind of input; the settings include gains large
// enough that the corrected norm leaves the Newton step's range.
TEST(FilterEquivalence, OneStepMatchesTheTextbookFormToRounding) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worst_madgwick = 0, worst_mahony = 0, worst_bias = 0;
  for (int k = 0; k < 200000; ++k) {
    const Input in = random_input(rng, true);
    MadgwickSettings ms;
    ms.beta = u(rng) < 0.5 ? 0.033 : 3.0 * u(rng);
    MadgwickState a, b;
    a.q = b.q = random_unit(rng);
    madgwick_step(ms, a, in.gyro, in.accel, in.dt);
    madgwick_step_textbook(ms, b, in.gyro, in.accel, in.dt);
    ASSERT_TRUE(a.q.coeffs().allFinite());
    worst_madgwick = std::max(worst_madgwick, angle(a.q, b.q));

    MahonySettings hs;
    if (u(rng) < 0.5) hs.kp = 20.0 * u(rng), hs.ki = u(rng);
    MahonyState c, d;
    c.q = d.q = random_unit(rng);
    c.bias_rad_s = d.bias_rad_s =
        Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5) * 2.0 * hs.max_bias_rad_s;
    if (u(rng) < 0.3) hs.integral_error_limit = 1.0;  // the integral acts on large errors too
    if (u(rng) < 0.3) hs.max_bias_rad_s *= 0.99;      // and the clamp acts
    c.bias_rad_s = d.bias_rad_s =
        c.bias_rad_s.cwiseMax(-hs.max_bias_rad_s).cwiseMin(hs.max_bias_rad_s);
    mahony_step(hs, c, in.gyro, in.accel, in.dt);
    mahony_step_textbook(hs, d, in.gyro, in.accel, in.dt);
    ASSERT_TRUE(c.q.coeffs().allFinite());
    worst_mahony = std::max(worst_mahony, angle(c.q, d.q));
    worst_bias = std::max(worst_bias, (c.bias_rad_s - d.bias_rad_s).cwiseAbs().maxCoeff());
  }
  std::printf("one step: madgwick %.2e rad, mahony %.2e rad, mahony bias %.2e rad/s\n",
              worst_madgwick, worst_mahony, worst_bias);
  EXPECT_LT(worst_madgwick, 1e-14);
  EXPECT_LT(worst_mahony, 1e-14);
  EXPECT_LT(worst_bias, 1e-16);  // a few units in the last place of |b̂| ≤ 0.09 rad/s
}

// 10^6 chained steps at 100 Hz with the default settings, as the tracker runs them.
TEST(FilterEquivalence, LongRunsStayTogether) {
  std::mt19937 rng(5);
  MadgwickSettings ms;
  MahonySettings hs;
  MadgwickState a, b;
  MahonyState c, d;
  double worst_madgwick = 0, worst_mahony = 0, worst_bias = 0;
  for (int k = 0; k < 1000000; ++k) {
    const Input in = random_input(rng, false);
    madgwick_step(ms, a, in.gyro, in.accel, in.dt);
    madgwick_step_textbook(ms, b, in.gyro, in.accel, in.dt);
    mahony_step(hs, c, in.gyro, in.accel, in.dt);
    mahony_step_textbook(hs, d, in.gyro, in.accel, in.dt);
    worst_madgwick = std::max(worst_madgwick, angle(a.q, b.q));
    worst_mahony = std::max(worst_mahony, angle(c.q, d.q));
    worst_bias = std::max(worst_bias, (c.bias_rad_s - d.bias_rad_s).cwiseAbs().maxCoeff());
  }
  std::printf("1e6 steps: madgwick %.2e rad, mahony %.2e rad, mahony bias %.2e rad/s\n",
              worst_madgwick, worst_mahony, worst_bias);
  EXPECT_LT(worst_madgwick, 1e-12);
  EXPECT_LT(worst_mahony, 1e-12);
  EXPECT_LT(worst_bias, 1e-14);
  // Both forms leave the norm where their Newton renormalisation does (1e-7 for Madgwick's
  // larger correction, renormalize_near_unit); equally so.
  EXPECT_NEAR(a.q.norm(), b.q.norm(), 1e-14);
  EXPECT_NEAR(c.q.norm(), d.q.norm(), 1e-14);
}

}  // namespace

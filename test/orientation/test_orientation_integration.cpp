// Gyro integration against closed forms (thesis eq. 3.9-3.12, 5.13-5.14).
#include "orientation/orientation_integration.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace forearm;

namespace {

Quat run(Filter integrator, Quat q, const Vec3& omega, double dt, int steps) {
  for (int i = 0; i < steps; ++i) q = integrate(integrator, q, omega, dt);
  return q;
}

class ConstantRate : public ::testing::TestWithParam<Vec3> {};

TEST_P(ConstantRate, ExactUpdateMatchesTheClosedForm) {
  const Vec3 axis = GetParam().normalized();
  const double rate = 2.0, dt = 0.01;
  const int steps = 157;
  const Quat q = run(Filter::kExact, Quat::Identity(), rate * axis, dt, steps);
  const Quat expected = axis_angle(axis, rate * dt * steps);
  EXPECT_LT(angle_between(q, expected), 1e-12);
}

// Euler plus renormalisation advances a constant rate by exactly 2·atan(|ω|dt/2) per step, which
// is short of |ω|dt by about (|ω|dt)³/12: the test sees that deficit, so it would notice an
// integrator that is secretly exact or not first order.
TEST_P(ConstantRate, EulerUpdateAdvancesByTheRenormalisedChord) {
  const Vec3 axis = GetParam().normalized();
  const double rate = 2.0, dt = 0.01;
  const int steps = 157;
  const Quat q = run(Filter::kEuler, Quat::Identity(), rate * axis, dt, steps);
  const double per_step = 2.0 * std::atan(rate * dt / 2.0);
  EXPECT_LT(angle_between(q, axis_angle(axis, per_step * steps)), 1e-12);
  const double deficit = angle_between(q, axis_angle(axis, rate * dt * steps));
  EXPECT_NEAR(deficit, steps * std::pow(rate * dt, 3) / 12.0, 1e-7);
}

INSTANTIATE_TEST_SUITE_P(EachAxis, ConstantRate,
                         ::testing::Values(Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ(),
                                           Vec3(1, -2, 0.5), Vec3(-1, 0, -1)));

// dq_NS/dt = ½ q_NS ⊗ (0, ω_S): the rate is in the sensor frame, so it composes on the right.
TEST(OrientationIntegration, BodyRateComposesOnTheRight) {
  const Quat q0 = rot_x(kPi / 2);
  for (Filter integrator : {Filter::kEuler, Filter::kExact}) {
    const Quat q = run(integrator, q0, Vec3(0, 0, 1.0), 1e-4, 10000);  // 1 rad about S z
    EXPECT_LT(angle_between(q, q0 * rot_z(1.0)), 1e-6) << filter_name(integrator);
    EXPECT_GT(angle_between(q, rot_z(1.0) * q0), 0.5) << filter_name(integrator);
  }
}

TEST(OrientationIntegration, StepSeriesAndTrigonometryAgreeAtTheSwitch) {
  // a² = 0.0625 is where rotation_step switches from the series to std::sin/cos.
  const double dt = 0.01;
  for (double a : {0.2499999, 0.25, 0.2500001, 1e-9, 0.1}) {
    const Vec3 omega = Vec3(0.3, -0.4, 0.866).normalized() * (2.0 * a / dt);
    const Quat step = rotation_step(omega, dt);
    const Quat expected = axis_angle(omega, omega.norm() * dt);
    EXPECT_LT(angle_between(step, expected), 1e-15) << a;
    EXPECT_NEAR(step.norm(), 1.0, 1e-15);
  }
  EXPECT_EQ(rotation_step(Vec3::Zero(), 0.01).w(), 1.0);
}

TEST(OrientationIntegration, StaysUnitOverAMillionSteps) {
  for (Filter integrator : {Filter::kEuler, Filter::kExact}) {
    const Quat q = run(integrator, Quat::Identity(), Vec3(0.7, -1.3, 2.1), 1e-3, 1000000);
    EXPECT_NEAR(q.norm(), 1.0, 1e-12) << filter_name(integrator);
  }
}

TEST(OrientationIntegration, IntegratorNamesRoundTripAndBadNamesSayWhatIsAccepted) {
  EXPECT_EQ(parse_filter(filter_name(Filter::kEuler)), Filter::kEuler);
  EXPECT_EQ(parse_filter(filter_name(Filter::kExact)), Filter::kExact);
  try {
    parse_filter("rk4");
    FAIL() << "expected an exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'euler' or 'exact'"), std::string::npos);
  }
}

}  // namespace

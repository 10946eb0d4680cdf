// The orientation-based control law (thesis eq. 5.17-5.21, Fig. 5.8) against closed forms.
#include "orientation/orientation_control.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace forearm;

namespace {

// The sensor orientation when the forearm has orientation q_nb and the sensor is mounted q_sb:
// q_NS = q_NB ⊗ q_BS, written independently of the code under test.
Quat sensor_orientation(const Quat& q_nb, const Quat& q_sb) { return q_nb * q_sb.conjugate(); }

Vec2 setpoint_after_forearm_rotation(const Quat& forearm_rotation, const Quat& q_sb,
                                     const Quat& q_nb_at_activation = Quat::Identity(),
                                     OrientationControlSettings settings = {}) {
  Activation a;
  a.q_ns_at_activation = sensor_orientation(q_nb_at_activation, q_sb);
  const Quat q_now = sensor_orientation(q_nb_at_activation * forearm_rotation, q_sb);
  return orientation_setpoint(settings, q_sb, a, q_now);
}

const Quat kMounts[] = {Quat::Identity(), axis_angle(Vec3(1, 2, 3), 2.1),
                        axis_angle(Vec3(0, 1, 0), kPi / 2), axis_angle(Vec3(-1, 0, 1), 0.4)};

TEST(OrientationControl, NoMotionGivesTheActivationSetpoint) {
  OrientationControlSettings settings;
  Activation a;
  a.q_ns_at_activation = axis_angle(Vec3(3, 1, -2), 1.2);
  a.phi0_rad = Vec2(0.3, -0.2);
  const Vec2 phi = orientation_setpoint(settings, kMounts[1], a, a.q_ns_at_activation);
  EXPECT_NEAR(phi.x(), 0.3, 1e-14);
  EXPECT_NEAR(phi.y(), -0.2, 1e-14);
}

TEST(OrientationControl, RotationAboutForearmZMovesOnlyPhi1) {
  for (const Quat& mount : kMounts) {
    for (double psi_deg : {-15.0, -3.0, 4.0, 11.0}) {
      const double psi = deg_to_rad(psi_deg);
      const Vec2 phi = setpoint_after_forearm_rotation(rot_z(psi), mount);
      EXPECT_NEAR(phi.x(), 5.0 * std::sin(psi), 1e-12);  // e_x → (cos ψ, sin ψ, 0)
      EXPECT_NEAR(phi.y(), 0.0, 1e-12);
    }
  }
}

TEST(OrientationControl, RotationAboutForearmYMovesOnlyPhi2) {
  for (const Quat& mount : kMounts) {
    for (double theta_deg : {-12.0, 2.0, 9.0}) {
      const double theta = deg_to_rad(theta_deg);
      const Vec2 phi = setpoint_after_forearm_rotation(rot_y(theta), mount);
      EXPECT_NEAR(phi.x(), 0.0, 1e-12);
      EXPECT_NEAR(phi.y(), -5.0 * std::sin(theta), 1e-12);  // e_x → (cos θ, 0, −sin θ)
    }
  }
}

TEST(OrientationControl, RotationAboutForearmXMovesNeither) {
  for (const Quat& mount : kMounts) {
    const Vec2 phi = setpoint_after_forearm_rotation(rot_x(deg_to_rad(70.0)), mount,
                                                     axis_angle(Vec3(1, 1, 0), 0.8));
    EXPECT_NEAR(phi.x(), 0.0, 1e-12);
    EXPECT_NEAR(phi.y(), 0.0, 1e-12);
  }
}

TEST(OrientationControl, OnlyMotionSinceActivationCounts) {
  // The same forearm rotation from two different activation orientations gives one set-point.
  const Quat motion = rot_z(0.1) * rot_y(-0.05);
  const Vec2 a = setpoint_after_forearm_rotation(motion, kMounts[1], Quat::Identity());
  const Vec2 b =
      setpoint_after_forearm_rotation(motion, kMounts[1], axis_angle(Vec3(2, -1, 5), 2.7));
  EXPECT_NEAR((a - b).norm(), 0.0, 1e-12);
}

// Fig. 5.8: with k = 5, 90° of wrist motion needs 18.3° of forearm rotation, and the
// sensitivity dφ/dψ falls from 5 at rest to 4.75 there.
TEST(OrientationControl, GainFiveMapsEighteenPointThreeDegreesToNinety) {
  const Quat mount = kMounts[3];
  OrientationControlSettings wide;
  wide.limits.min_rad = Vec2::Constant(-10.0);
  wide.limits.max_rad = Vec2::Constant(10.0);
  auto phi1_deg = [&](double psi_deg) {
    return rad_to_deg(
        setpoint_after_forearm_rotation(rot_z(deg_to_rad(psi_deg)), mount, Quat::Identity(), wide)
            .x());
  };
  // Bisection for the forearm angle that gives 90°.
  double lo = 0, hi = 30;
  for (int i = 0; i < 60; ++i) (phi1_deg(0.5 * (lo + hi)) < 90.0 ? lo : hi) = 0.5 * (lo + hi);
  EXPECT_NEAR(lo, 18.3, 0.05);
  const double h = 1e-4;
  const double sensitivity_at_90 = (phi1_deg(lo + h) - phi1_deg(lo - h)) / (2 * h);
  const double sensitivity_at_0 = (phi1_deg(h) - phi1_deg(-h)) / (2 * h);
  EXPECT_NEAR(sensitivity_at_90, 4.75, 0.01);
  EXPECT_NEAR(sensitivity_at_0, 5.0, 1e-6);
}

TEST(OrientationControl, SetpointsNeverLeaveTheJointLimits) {
  OrientationControlSettings settings;
  settings.limits.min_rad = Vec2(deg_to_rad(-60), deg_to_rad(-45));
  settings.limits.max_rad = Vec2(deg_to_rad(70), deg_to_rad(45));
  for (double angle : {-1.5, -0.6, 0.6, 1.5}) {
    const Vec2 phi = setpoint_after_forearm_rotation(rot_z(angle) * rot_y(angle), Quat::Identity(),
                                                     Quat::Identity(), settings);
    EXPECT_GE(phi.x(), settings.limits.min_rad.x() - 1e-15);
    EXPECT_LE(phi.x(), settings.limits.max_rad.x() + 1e-15);
    EXPECT_GE(phi.y(), settings.limits.min_rad.y() - 1e-15);
    EXPECT_LE(phi.y(), settings.limits.max_rad.y() + 1e-15);
  }
  const Vec2 big =
      setpoint_after_forearm_rotation(rot_z(1.0), Quat::Identity(), Quat::Identity(), settings);
  EXPECT_DOUBLE_EQ(big.x(), deg_to_rad(70));
}

TEST(OrientationControl, RotationOnlyHoldsFlexionAtZero) {
  OrientationControlSettings settings;
  settings.rotation_only = true;
  const Vec2 phi = setpoint_after_forearm_rotation(rot_z(0.1) * rot_y(0.1), Quat::Identity(),
                                                   Quat::Identity(), settings);
  EXPECT_GT(std::abs(phi.x()), 0.3);
  EXPECT_EQ(phi.y(), 0.0);
}

}  // namespace

// Co-contraction activation, the sensor-to-forearm alignment (eq. 5.15-5.16) and the joint
// dynamics model, against hand-built inputs.
#include "orientation/cocontraction.hpp"
#include "orientation/forearm_alignment.hpp"
#include "orientation/joint_dynamics.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace forearm;

namespace {

TEST(CoContraction, BothChannelsTogetherActivateOnce) {
  CoContractionSettings s;
  CoContractionState st;
  int events = 0;
  for (double t = 0; t < 3.0; t += 0.01) {
    const bool on = t > 1.0 && t < 1.5;
    events += cocontraction_step(s, st, t, on ? 0.6 : 0.0, (on && t > 1.1) ? 0.6 : 0.0);
  }
  EXPECT_EQ(events, 1);
}

TEST(CoContraction, OneChannelOrRisesTooFarApartDoNot) {
  CoContractionSettings s;
  CoContractionState a, b;
  int events = 0;
  for (double t = 0; t < 3.0; t += 0.01) {
    events += cocontraction_step(s, a, t, t > 1.0 ? 0.8 : 0.0, 0.0);
    events += cocontraction_step(s, b, t, t > 1.0 ? 0.8 : 0.0, t > 1.5 ? 0.8 : 0.0);  // 0.5 s apart
  }
  EXPECT_EQ(events, 0);
}

// A sensor mounted with a known rotation: the alignment from the two poses recovers it.
TEST(ForearmAlignment, RecoversTheMountingFromTwoPoses) {
  const Quat q_sb = axis_angle(Vec3(1, -2, 0.7), 1.9);
  const double g = 9.81;
  // Vertical, hand down: forearm x points down in N, so up (N z) is −x in B.
  const Vec3 up_b_vertical(-1, 0, 0), up_b_horizontal(0, 0, 1);
  AlignmentPose v{q_sb * (g * up_b_vertical), 0.001, 3.0},
      h{q_sb * (g * up_b_horizontal), 0.001, 3.0};
  AlignmentSettings settings;
  settings.g = g;
  const AlignmentResult r = align_forearm(v, h, settings);
  ASSERT_TRUE(r.accepted) << r.reason;
  EXPECT_LT(angle_between(r.q_sb, q_sb), 1e-12);
  EXPECT_NEAR(r.axis_angle_deg, 90.0, 1e-9);
}

TEST(ForearmAlignment, ResultIsAProperRotationWhenThePosesAreNotOrthogonal) {
  const Quat q_sb = axis_angle(Vec3(0, 1, 0), 0.3);
  AlignmentPose v{q_sb * Vec3(-9.8, 0, 0), 0, 2},
      h{q_sb * (9.8 * Vec3(0.17, 0, 0.985).normalized()), 0, 2};
  const AlignmentResult r = align_forearm(v, h, {});
  ASSERT_TRUE(r.accepted) << r.reason;
  EXPECT_NEAR((r.a_sb.transpose() * r.a_sb - Mat3::Identity()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(r.a_sb.determinant(), 1.0, 1e-12);
  EXPECT_NEAR(r.axis_angle_deg, 90.0 - rad_to_deg(std::asin(0.17 / Vec3(0.17, 0, 0.985).norm())),
              1e-6);
  // x, the forearm axis, is kept as measured.
  EXPECT_LT((r.a_sb.col(0) - q_sb * Vec3(1, 0, 0)).norm(), 1e-12);
}

TEST(ForearmAlignment, RefusesBadPosesWithTheReason) {
  AlignmentPose v{Vec3(-9.8, 0, 0), 0, 2}, same{Vec3(-9.8, 0.5, 0), 0, 2};
  auto r = align_forearm(v, same, {});
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.reason.find("apart, not 90"), std::string::npos) << r.reason;
  AlignmentPose moving{Vec3(0, 0, 9.8), 0.5, 2};
  r = align_forearm(v, moving, {});
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.reason.find("moved during the horizontal pose"), std::string::npos) << r.reason;
  AlignmentPose brief{Vec3(0, 0, 9.8), 0, 0.3};
  EXPECT_NE(align_forearm(v, brief, {}).reason.find("held 0.3 s"), std::string::npos);
}

TEST(JointDynamics, InstantaneousFollowsWithinLimits) {
  JointDynamicsSettings s;
  JointDynamicsState st;
  EXPECT_EQ(joint_dynamics_step(s, st, Vec2(0.3, -0.2), 0.01), Vec2(0.3, -0.2));
  EXPECT_DOUBLE_EQ(joint_dynamics_step(s, st, Vec2(3.0, 0.0), 0.01).x(), deg_to_rad(90.0));
}

TEST(JointDynamics, FirstOrderLagReachesSixtyThreePercentAfterTau) {
  JointDynamicsSettings s;
  s.model = JointDynamicsSettings::Model::kFirstOrder;
  s.time_constant_s = 0.2;
  JointDynamicsState st;
  Vec2 a;
  for (int k = 0; k < 20; ++k) a = joint_dynamics_step(s, st, Vec2(1.0, -1.0), 0.01);
  EXPECT_NEAR(a.x(), 1.0 - std::exp(-1.0), 1e-12);
  EXPECT_NEAR(a.y(), -(1.0 - std::exp(-1.0)), 1e-12);
}

TEST(JointDynamics, SpeedAndAccelerationLimitsHold) {
  JointDynamicsSettings s;
  s.max_speed_rad_s = 1.0;
  s.max_accel_rad_s2 = 5.0;
  JointDynamicsState st;
  double last_speed = 0;
  for (int k = 0; k < 200; ++k) {
    joint_dynamics_step(s, st, Vec2(1.2, 0), 0.01);
    EXPECT_LE(std::abs(st.speed_rad_s.x()), 1.0 + 1e-12);
    EXPECT_LE(std::abs(st.speed_rad_s.x() - last_speed), 5.0 * 0.01 + 1e-12);
    last_speed = st.speed_rad_s.x();
  }
  EXPECT_NEAR(st.angle_rad.x(), 1.2, 0.02);
}

TEST(JointDynamics, SecondOrderSettlesOnTheTarget) {
  JointDynamicsSettings s;
  s.model = JointDynamicsSettings::Model::kSecondOrder;
  s.natural_frequency_hz = 2.0;
  s.damping_ratio = 0.7;
  JointDynamicsState st;
  double peak = 0;
  for (int k = 0; k < 300; ++k)
    peak = std::max(peak, joint_dynamics_step(s, st, Vec2(0.5, 0), 0.005).x());
  EXPECT_NEAR(st.angle_rad.x(), 0.5, 1e-3);
  // Overshoot of a ζ = 0.7 second-order step: exp(−πζ/√(1−ζ²)) ≈ 4.6 %.
  EXPECT_NEAR(peak / 0.5 - 1.0, std::exp(-kPi * 0.7 / std::sqrt(1 - 0.49)), 0.01);
}

}  // namespace

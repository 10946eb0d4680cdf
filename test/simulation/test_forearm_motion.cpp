// The scripted motion's rates are the derivative of its orientation (checked numerically), so
// the simulator's gyro and its ground-truth orientation agree.
#include "simulation/forearm_motion.hpp"

#include <gtest/gtest.h>

using namespace forearm;

namespace {

TEST(ForearmMotion, BodyRateIsTheDerivativeOfTheOrientation) {
  MotionScript script = demo_motion_script(8.0, 1.0);
  script.q_nb0 = axis_angle(Vec3(1, 2, 0), 0.7);
  const double h = 1e-6;
  for (double t = 0.0; t < 8.5; t += 0.0371) {
    const ForearmState s = forearm_motion_at(script, t);
    const Quat dq =
        forearm_motion_at(script, t - h).q_nb.conjugate() * forearm_motion_at(script, t + h).q_nb;
    // q(t+h) = q(t-h) ⊗ exp(½ ω 2h) for a body rate ω.
    const Eigen::AngleAxisd aa(dq);
    const Vec3 numeric = aa.axis() * aa.angle() / (2 * h);
    EXPECT_LT((numeric - s.omega_b_rad_s).norm(), 1e-5) << "t=" << t;
  }
}

// The angular acceleration and the elbow's acceleration are the derivatives of the rate and the
// second derivative of the displacement (central differences), on a forearm-like motion whose
// three angles and elbow move together.
TEST(ForearmMotion, AccelerationsAreTheDerivativesOfRateAndDisplacement) {
  ForearmLikeSettings f;
  f.duration_s = 20.0;
  f.seed = 3;
  f.translation_range_m = 0.03;
  MotionScript script = forearm_like_motion(f);
  script.q_nb0 = axis_angle(Vec3(1, -2, 1), 0.5);
  const double h = 1e-4;
  double peak_alpha = 0, peak_elbow = 0;
  for (double t = 0.0; t < 20.0; t += 0.0113) {
    const ForearmState s = forearm_motion_at(script, t), before = forearm_motion_at(script, t - h),
                       after = forearm_motion_at(script, t + h);
    const Vec3 alpha = (after.omega_b_rad_s - before.omega_b_rad_s) / (2 * h);
    const Vec3 elbow = (after.elbow_n_m - 2.0 * s.elbow_n_m + before.elbow_n_m) / (h * h);
    EXPECT_LT((alpha - s.alpha_b_rad_s2).norm(), 1e-4 * (1.0 + alpha.norm())) << "t=" << t;
    EXPECT_LT((elbow - s.elbow_accel_n_m_s2).norm(), 1e-4) << "t=" << t;
    EXPECT_LE(s.elbow_n_m.cwiseAbs().maxCoeff(), f.translation_range_m + 1e-12);
    peak_alpha = std::max(peak_alpha, alpha.norm());
    peak_elbow = std::max(peak_elbow, elbow.norm());
  }
  EXPECT_GT(peak_alpha, 10.0);  // rad/s²: the check saw real motion
  EXPECT_GT(peak_elbow, 0.1);   // m/s²
}

TEST(ForearmMotion, KeyframesAreReachedAtRest) {
  const MotionScript script = demo_motion_script(8.0, 1.0);
  for (const MotionKeyframe& k : script.keyframes) {
    const ForearmState s = forearm_motion_at(script, k.t_s);
    EXPECT_NEAR(s.yaw_rad, k.yaw_rad, 1e-12);
    EXPECT_NEAR(s.pitch_rad, k.pitch_rad, 1e-12);
    EXPECT_NEAR(s.roll_rad, k.roll_rad, 1e-12);
    EXPECT_LT(s.omega_b_rad_s.norm(), 1e-9);
  }
  EXPECT_DOUBLE_EQ(script.duration_s(), 8.0);
  EXPECT_LT(forearm_motion_at(script, 0.5).omega_b_rad_s.norm(), 1e-12);  // the rest
}

TEST(ForearmMotion, ADemoLongerThanItsRestIsRequired) {
  EXPECT_THROW(demo_motion_script(1.0, 2.0), std::invalid_argument);
}

}  // namespace

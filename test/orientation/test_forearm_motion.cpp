// The scripted motion's rates are the derivative of its orientation (checked numerically), so
// the simulator's gyro and its ground-truth orientation agree.
#include "orientation/forearm_motion.hpp"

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

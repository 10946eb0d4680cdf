// The motion generators: a calibration sequence covers the sphere of gravity directions with
// the asked number of static poses; forearm-like motion stays in its ranges and has rests.
#include "acquisition/simulated_imu.hpp"
#include "simulation/forearm_motion.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace forearm;

namespace {

TEST(ScriptedMotions, CalibrationSequenceHoldsEachPoseAndCoversTheSphere) {
  CalibrationSequenceSettings c;
  c.poses = 30;
  c.hold_s = 2.0;
  c.seed = 9;
  const MotionScript script = calibration_sequence(c);
  const auto holds = static_intervals(script);
  ASSERT_EQ(int(holds.size()), 30);
  EXPECT_DOUBLE_EQ(holds.front().first, 0.0);  // no initial rest longer than a pose
  std::vector<Vec3> up;
  for (const auto& [a, b] : holds) {
    EXPECT_NEAR(b - a, 2.0, 1e-12);
    const ForearmState mid = forearm_motion_at(script, 0.5 * (a + b));
    EXPECT_LT(mid.omega_b_rad_s.norm(), 1e-12);
    up.push_back(mid.q_nb.conjugate() * Vec3::UnitZ());  // gravity direction in B
  }
  // Every direction of the sphere is within 40° of some pose's gravity direction.
  double worst = 0;
  for (int i = 0; i < 400; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / 400, r = std::sqrt(1 - z * z);
    const Vec3 d(r * std::cos(2.4 * i), r * std::sin(2.4 * i), z);
    double best = kPi;
    for (const Vec3& u : up) best = std::min(best, std::acos(std::clamp(u.dot(d), -1.0, 1.0)));
    worst = std::max(worst, best);
  }
  EXPECT_LT(rad_to_deg(worst), 40.0);
}

TEST(ScriptedMotions, TheSimulatedGyroIsStillDuringCalibrationPoses) {
  SimulatedImuSettings s;
  s.rate_hz = 100;
  CalibrationSequenceSettings c;
  c.poses = 6;
  s.motion = calibration_sequence(c);
  SimulatedImu imu(s);
  const auto holds = static_intervals(s.motion);
  for (int64_t k = 0; k < int64_t(s.motion.duration_s() * 100); ++k) {
    const ImuSample x = imu.sample(k);
    const double t = k / 100.0;
    for (const auto& [a, b] : holds) {
      if (t > a + 0.011 && t <= b) {
        EXPECT_LT(x.gyro_rad_s.norm(), 1e-9) << t;
      }
    }
  }
}

TEST(ScriptedMotions, ForearmLikeMotionStaysInHumanRangesWithRests) {
  ForearmLikeSettings f;
  f.duration_s = 120;
  f.seed = 4;
  const MotionScript script = forearm_like_motion(f);
  EXPECT_NEAR(script.duration_s(), 120.0, 1e-9);
  for (const MotionKeyframe& k : script.keyframes) {
    EXPECT_LE(std::abs(k.yaw_rad), f.yaw_range_rad);
    EXPECT_GE(k.pitch_rad, f.pitch_min_rad);
    EXPECT_LE(k.pitch_rad, f.pitch_max_rad);
    EXPECT_LE(std::abs(k.roll_rad), f.roll_range_rad);
  }
  // No angle moves faster than max_rate (checked on the motion itself, 1 ms apart).
  double peak = 0;
  for (double t = 0; t < 120.0; t += 0.001) {
    const ForearmState a = forearm_motion_at(script, t), b = forearm_motion_at(script, t + 0.001);
    peak = std::max({peak, std::abs(b.yaw_rad - a.yaw_rad), std::abs(b.pitch_rad - a.pitch_rad),
                     std::abs(b.roll_rad - a.roll_rad)});
  }
  EXPECT_LE(peak / 0.001, f.max_rate_rad_s * 1.01);
  const auto rests = static_intervals(script);
  ASSERT_GE(rests.size(), 5u);
  EXPECT_NEAR(rests.front().second - rests.front().first, f.initial_rest_s, 1e-12);
  for (size_t i = 1; i < rests.size(); ++i) {
    const double len = rests[i].second - rests[i].first;
    if (rests[i].second < 120.0 - 1e-9) {
      EXPECT_GE(len, f.rest_min_s - 1e-9);
      EXPECT_LE(len, f.rest_max_s + 1e-9);
    }
  }
}

TEST(ScriptedMotions, StaticMotionHoldsItsOrientation) {
  const Quat q = axis_angle(Vec3(0, 1, 1), 0.7);
  const MotionScript script = static_motion(q, 10.0);
  for (double t : {0.0, 3.3, 12.0}) {
    EXPECT_LT(angle_between(forearm_motion_at(script, t).q_nb, q), 1e-12);
    EXPECT_EQ(forearm_motion_at(script, t).omega_b_rad_s, Vec3::Zero());
  }
}

}  // namespace

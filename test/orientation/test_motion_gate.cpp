// The motion gate of the aided filters (accel_aiding.hpp): open only after still_hold_s of low
// rate and steady specific force, closed at once by a step of the reading, and not fooled by a
// non-finite reading in a rest.
#include "orientation/accel_aiding.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace forearm;

namespace {

constexpr double kDt = 0.01;
const Vec3 kGravity(0.0, 0.0, kStandardGravity);

// Samples of a rest until the gate is open; returns how many it took.
int open_at_rest(const AccelWeightSettings& s, MotionGateState& g) {
  int n = 0;
  while (motion_gate(s, g, Vec3::Zero(), kGravity, kDt) == 0.0 && n < 1000) ++n;
  return n + 1;
}

TEST(MotionGate, OpensAfterTheHoldAndAStepOfTheReadingClosesIt) {
  const AccelWeightSettings s;
  MotionGateState g;
  const int n = open_at_rest(s, g);
  EXPECT_NEAR(n * kDt, s.still_hold_s, 1.5 * kDt);
  // A push of 2 × the step threshold with the rate still low: the first samples of a movement.
  EXPECT_EQ(motion_gate(s, g, Vec3::Zero(), kGravity + Vec3(2.0 * s.still_accel_m_s2, 0, 0), kDt),
            0.0);
  // A rate above the threshold closes it too.
  open_at_rest(s, g);
  EXPECT_EQ(motion_gate(s, g, Vec3(2.0 * s.still_rate_rad_s, 0, 0), kGravity, kDt), 0.0);
}

TEST(MotionGate, ANonFiniteReadingInARestDoesNotHideTheNextMovement) {
  const AccelWeightSettings s;
  MotionGateState g;
  open_at_rest(s, g);
  EXPECT_EQ(motion_gate(s, g, Vec3::Zero(), Vec3(NAN, 0.0, kStandardGravity), kDt), 0.0);
  // The rest goes on and the gate opens again; then a movement starts with a step of the reading.
  EXPECT_LE(open_at_rest(s, g) * kDt, s.still_hold_s + 2.0 * kDt);
  EXPECT_EQ(motion_gate(s, g, Vec3::Zero(), kGravity + Vec3(0, 2.0 * s.still_accel_m_s2, 0), kDt),
            0.0);
}

}  // namespace

// One test per rule of the four-channel sEMG control (thesis §3.2, Fig. 3.2), with timed
// synthetic envelopes.
#include "orientation/four_channel_control.hpp"

#include <gtest/gtest.h>

#include <functional>

using namespace forearm;

namespace {

FourChannelSettings settings() {
  FourChannelSettings s;
  s.u_on_v = 0.1;
  s.u_high_v = 0.5;
  s.t_s = 0.8;
  s.v_max_rad_s = 2.0;
  return s;
}

// Runs envelopes u(t) at 100 Hz from t0 to t1; returns the last output.
FourChannelOutput run(const FourChannelSettings& s, FourChannelState& st, double t0, double t1,
                      const std::function<std::pair<double, double>(double)>& u) {
  FourChannelOutput out;
  for (double t = t0; t <= t1 + 1e-9; t += 0.01) {
    const auto [u1, u2] = u(t);
    out = four_channel_step(s, st, t, u1, u2);
  }
  return out;
}

TEST(FourChannelControl, BelowUonNothingMoves) {
  FourChannelState st;
  const auto out = run(settings(), st, 0, 1, [](double) { return std::pair{0.09, 0.05}; });
  EXPECT_EQ(out.velocity_rad_s, 0.0);
  EXPECT_TRUE(out.relaxed);
  EXPECT_EQ(out.joint, 0);
}

TEST(FourChannelControl, VelocityIsProportionalBetweenTheThresholds) {
  const FourChannelSettings s = settings();
  for (double u : {0.15, 0.3, 0.45}) {
    FourChannelState st;
    const auto out = run(s, st, 0, 2, [&](double t) {
      return std::pair{std::min(u, 0.1 + t * 0.5), 0.0};
    });
    EXPECT_NEAR(out.velocity_rad_s, 2.0 * (u - 0.1) / (0.5 - 0.1), 1e-12) << u;
  }
  FourChannelState st;
  EXPECT_NEAR(four_channel_speed(s, 0.7), 2.0, 1e-15);  // saturates at v_max above U_high
}

TEST(FourChannelControl, ChannelOneTurnsOneWayChannelTwoTheOther) {
  const FourChannelSettings s = settings();
  FourChannelState a, b;
  const auto one = run(s, a, 0, 2, [](double t) {
    return std::pair{std::min(0.3, 0.1 + 0.1 * t), 0.0};
  });
  const auto two = run(s, b, 0, 2, [](double t) {
    return std::pair{0.0, std::min(0.3, 0.1 + 0.1 * t)};
  });
  EXPECT_GT(one.velocity_rad_s, 0.0);
  EXPECT_LT(two.velocity_rad_s, 0.0);
  EXPECT_NEAR(one.velocity_rad_s, -two.velocity_rad_s, 1e-12);
}

TEST(FourChannelControl, TheStrongerChannelSetsTheDirection) {
  FourChannelState st;
  const auto out = run(settings(), st, 0, 3, [](double t) {
    return std::pair{std::min(0.2, 0.1 + 0.05 * t), std::min(0.35, 0.1 + 0.1 * t)};
  });
  EXPECT_NEAR(out.velocity_rad_s, -2.0 * (0.35 - 0.1) / 0.4, 1e-12);
}

TEST(FourChannelControl, ASlowRiseStaysInRotation) {
  FourChannelState st;
  // U_on to U_high in 1.2 s (> t_s = 0.8 s).
  const auto out = run(settings(), st, 0, 2, [](double t) {
    return std::pair{std::min(0.6, 0.1 + t / 3.0), 0.0};
  });
  EXPECT_EQ(out.joint, 0);
  EXPECT_NEAR(out.velocity_rad_s, 2.0, 1e-12);
}

TEST(FourChannelControl, AFastRiseSwitchesToFlexion) {
  FourChannelState st;
  bool switched = false;
  FourChannelOutput out;
  // U_on to U_high in 0.4 s (< t_s), then held between the thresholds.
  for (double t = 0; t <= 2.0; t += 0.01) {
    const double u = t < 0.5 ? 0.1 + t : 0.3;
    out = four_channel_step(settings(), st, t, 0.0, u);
    switched |= out.switched;
  }
  EXPECT_TRUE(switched);
  EXPECT_EQ(out.joint, 1);
  EXPECT_NEAR(out.velocity_rad_s, -2.0 * 0.2 / 0.4, 1e-12);  // flexion, in channel 2's direction
}

TEST(FourChannelControl, RelaxingReturnsToRotation) {
  FourChannelState st;
  for (double t = 0; t <= 1.0; t += 0.01)
    four_channel_step(settings(), st, t, t < 0.5 ? 0.1 + t : 0.3, 0.0);
  ASSERT_EQ(st.joint, 1);
  auto out = four_channel_step(settings(), st, 1.01, 0.05, 0.02);
  EXPECT_TRUE(out.relaxed);
  EXPECT_EQ(out.joint, 0);
  out = four_channel_step(settings(), st, 1.02, 0.2, 0.0);  // a slow start again: rotation
  EXPECT_EQ(out.joint, 0);
  EXPECT_GT(out.velocity_rad_s, 0.0);
}

TEST(FourChannelControl, TheSecondModeCanBeDisabled) {
  FourChannelSettings s = settings();
  s.second_mode_enabled = false;
  FourChannelState st;
  FourChannelOutput out;
  for (double t = 0; t <= 1.0; t += 0.01)
    out = four_channel_step(s, st, t, t < 0.5 ? 0.1 + t : 0.3, 0.0);
  EXPECT_EQ(out.joint, 0);
  EXPECT_FALSE(out.switched);
}

TEST(FourChannelControl, BadSettingsAreNamed) {
  FourChannelSettings s = settings();
  s.u_high_v = 0.05;
  try {
    validate(s);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("u_high_v"), std::string::npos);
  }
}

}  // namespace

namespace {

// A channel that was not measured (NaN on EMG, FLAG_CHANNEL_MISSING) drives nothing; the other
// still drives with its own proportional speed, in its own direction.
TEST(FourChannelControl, AMissingChannelDrivesNothingAndLeavesTheOtherAlone) {
  const FourChannelSettings s = settings();
  FourChannelState st;
  // U2 = 0.3 V alone: -(0.3 - 0.1) / (0.5 - 0.1) * 2 rad/s = -1 rad/s, whatever U1 (missing) is.
  auto out = run(s, st, 0, 0.5, [](double) { return std::pair{NAN, 0.3}; });
  EXPECT_NEAR(out.velocity_rad_s, -1.0, 1e-12);
  EXPECT_EQ(out.joint, 0);
  FourChannelState st2;
  out = run(s, st2, 0, 0.5, [](double) { return std::pair{NAN, NAN}; });
  EXPECT_EQ(out.velocity_rad_s, 0.0);
  EXPECT_TRUE(out.relaxed);
}

}  // namespace

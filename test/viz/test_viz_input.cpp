// The input devices without a window: the mouse mapping of viz/input/mouse_input.hpp (the pointer
// over the cursor plot's square, ±90°, 2 px/° at 640 × 480) and the keyboard sEMG emulation's
// ramps (viz/input/keyboard_emg.hpp), also fed into the real four-channel control law to show that a
// plain hold drives rotation and a Shift hold switches to flexion.

#include "orientation/four_channel_control.hpp"
#include "viz/input/keyboard_emg.hpp"
#include "viz/input/mouse_input.hpp"

#include <gtest/gtest.h>

namespace forearm::viz {
namespace {

constexpr int kKeyJ = 74, kKeyK = 75, kKeyShift = 340, kKeyA = 65;

// The plot square at 640 × 480 is 360 px at (170, 50): centre (350, 230), 2 px/°.
TEST(MouseInput, CentreOfThePlotIsNeutral) {
  const Vec2 phi = mouse_to_phi(350, 230, 640, 480);
  EXPECT_NEAR(phi.x(), 0, 1e-12);
  EXPECT_NEAR(phi.y(), 0, 1e-12);
}

TEST(MouseInput, TwoPixelsPerDegreeRightIsRotationUpIsFlexion) {
  const Vec2 phi = mouse_to_phi(350 + 60, 230 - 40, 640, 480);
  EXPECT_NEAR(rad_to_deg(phi.x()), 30, 1e-9);
  EXPECT_NEAR(rad_to_deg(phi.y()), 20, 1e-9);
  const Vec2 down_left = mouse_to_phi(350 - 20, 230 + 90, 640, 480);
  EXPECT_NEAR(rad_to_deg(down_left.x()), -10, 1e-9);
  EXPECT_NEAR(rad_to_deg(down_left.y()), -45, 1e-9);
}

TEST(MouseInput, ClampedToTheJointLimits) {
  const Vec2 phi = mouse_to_phi(0, 479, 640, 480);  // far left, bottom: beyond the square
  EXPECT_NEAR(rad_to_deg(phi.x()), -90, 1e-9);
  EXPECT_NEAR(rad_to_deg(phi.y()), -90, 1e-9);
}

TEST(MouseInput, ScalesWithTheFrame) {
  // 1280 × 960: the square is 2 × 360 + … → px/° doubles roughly; the centre is still neutral
  // and the plot's right edge is +90°.
  const int w = 1280, h = 960;
  const int side = std::min(w - 90 - 30, h - 50 - 70);
  const int left = 90 + (w - 90 - 30 - side) / 2, top = 50 + (h - 50 - 70 - side) / 2;
  EXPECT_NEAR(rad_to_deg(mouse_to_phi(left + side, top + side / 2.0, w, h).x()), 90, 1e-9);
  EXPECT_NEAR(rad_to_deg(mouse_to_phi(left + side / 2.0, top, w, h).y()), 90, 1e-9);
}

TEST(KeyboardEmg, RestsAtTheRestLevel) {
  KeyboardEmg emg;
  const auto& u = emg.advance(1.0);
  EXPECT_DOUBLE_EQ(u[0], kKeyboardEmgRestV);
  EXPECT_DOUBLE_EQ(u[1], kKeyboardEmgRestV);
}

TEST(KeyboardEmg, HoldRampsUpLinearlyToTheMaximumAndReleaseRelaxes) {
  KeyboardEmg emg;
  EXPECT_TRUE(emg.key_pressed(kKeyJ));
  EXPECT_NEAR(emg.advance(0.5)[0], kKeyboardEmgRestV + 0.5 * kKeyboardEmgRiseVPerS, 1e-12);
  EXPECT_DOUBLE_EQ(emg.envelopes_v()[1], kKeyboardEmgRestV) << "K was not pressed";
  emg.advance(10.0);
  EXPECT_DOUBLE_EQ(emg.envelopes_v()[0], kKeyboardEmgMaxV);
  EXPECT_TRUE(emg.key_released(kKeyJ));
  EXPECT_NEAR(emg.advance(0.1)[0], kKeyboardEmgMaxV - 0.1 * kKeyboardEmgFallVPerS, 1e-12);
  emg.advance(10.0);
  EXPECT_DOUBLE_EQ(emg.envelopes_v()[0], kKeyboardEmgRestV);
}

TEST(KeyboardEmg, KChannelTwoShiftFastOtherKeysIgnored) {
  KeyboardEmg emg;
  EXPECT_FALSE(emg.key_pressed(kKeyA));
  emg.key_pressed(kKeyShift);
  emg.key_pressed(kKeyK);
  emg.key_released(kKeyShift);
  emg.key_pressed(kKeyK);  // a repeated press must not turn the fast hold into a slow one
  EXPECT_NEAR(emg.advance(0.05)[1], kKeyboardEmgRestV + 0.05 * kKeyboardEmgFastRiseVPerS, 1e-12);
  EXPECT_DOUBLE_EQ(emg.envelopes_v()[0], kKeyboardEmgRestV);
  EXPECT_DOUBLE_EQ(emg.advance(-1)[1], emg.advance(0)[1]) << "no step backwards";
}

// Steps the emulator and the four-channel law at 100 Hz for `seconds`; returns the last output.
FourChannelOutput run(KeyboardEmg& emg, FourChannelState& state, double& t, double seconds) {
  const FourChannelSettings settings;
  FourChannelOutput out;
  for (int i = 0; i < int(seconds * 100); ++i) {
    t += 0.01;
    const auto& u = emg.advance(0.01);
    out = four_channel_step(settings, state, t, u[0], u[1]);
  }
  return out;
}

TEST(KeyboardEmg, PlainHoldDrivesRotationShiftHoldSwitchesToFlexion) {
  KeyboardEmg emg;
  FourChannelState state;
  double t = 0;
  emg.key_pressed(kKeyJ);
  FourChannelOutput out = run(emg, state, t, 2.0);
  EXPECT_EQ(out.joint, 0) << "a 1.25 s rise from U_on to U_high is slower than t_s";
  EXPECT_GT(out.velocity_rad_s, 0);
  emg.key_released(kKeyJ);
  out = run(emg, state, t, 1.0);
  EXPECT_TRUE(out.relaxed);

  emg.key_pressed(kKeyShift);
  emg.key_pressed(kKeyJ);
  out = run(emg, state, t, 0.5);
  EXPECT_EQ(out.joint, 1) << "a fast contraction switches to flexion";
}

}  // namespace
}  // namespace forearm::viz

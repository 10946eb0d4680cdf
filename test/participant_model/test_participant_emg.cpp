// The simulated participant's sEMG: envelopes that invert the four-channel law, and the
// sequential strategy (rotation, relax, fast contraction to switch, flexion, relax) driving the
// real four_channel_step (thesis §3.2, Fig. 3.2).
#include "participant_model/participant_model.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace forearm;

TEST(ParticipantEmg, DriveInvertsTheProportionalLaw) {
  const ParticipantEmgSettings e;
  const FourChannelSettings c;  // U_on 0.1, U_high 0.6, v_max 90°/s
  EmgCommand cmd;
  cmd.mode = EmgMode::kDrive;
  cmd.direction = 1;
  cmd.speed_rad_s = 0.5 * c.v_max_rad_s;
  EmgEnvelopes u = emg_envelopes(e, c, cmd);
  EXPECT_DOUBLE_EQ(u.u1_v, 0.35);
  EXPECT_DOUBLE_EQ(u.u2_v, e.baseline_v);
  EXPECT_DOUBLE_EQ(four_channel_speed(c, u.u1_v), cmd.speed_rad_s);
  cmd.direction = -1;
  u = emg_envelopes(e, c, cmd);
  EXPECT_DOUBLE_EQ(u.u2_v, 0.35);
  FourChannelState st;
  EXPECT_LT(four_channel_step(c, st, 0.0, u.u1_v, u.u2_v).velocity_rad_s,
            0.0);  // channel 2 turns −
  // At zero intended speed a driving channel stays above U_on (the control must not relax).
  cmd.speed_rad_s = 0.0;
  EXPECT_DOUBLE_EQ(emg_envelopes(e, c, cmd).u2_v, c.u_on_v + e.hold_margin_v);
  cmd.mode = EmgMode::kRelax;
  u = emg_envelopes(e, c, cmd);
  EXPECT_LT(u.u1_v, c.u_on_v);
  EXPECT_LT(u.u2_v, c.u_on_v);
}

TEST(ParticipantEmg, BurstSwitchesTheRealControlToFlexion) {
  const ParticipantEmgSettings e;
  const FourChannelSettings c;
  FourChannelState st;
  EmgCommand cmd;
  cmd.mode = EmgMode::kSwitchBurst;
  cmd.direction = -1;
  bool switched = false;
  double t_switch = -1;
  for (int k = 0; k <= 10; ++k) {
    cmd.elapsed_s = k * 0.01;
    const EmgEnvelopes u = emg_envelopes(e, c, cmd);
    const FourChannelOutput o = four_channel_step(c, st, cmd.elapsed_s, u.u1_v, u.u2_v);
    if (o.switched) switched = true, t_switch = cmd.elapsed_s;
  }
  ASSERT_TRUE(switched);
  EXPECT_EQ(st.joint, 1);
  // U crosses U_high at (0.6 − 0.11) / (0.78 − 0.11) of the rise: well inside t_s.
  EXPECT_NEAR(t_switch, 0.08 * (0.6 - 0.11) / (1.3 * 0.6 - 0.11), 0.011);
}

// The whole person on emg4: a diagonal target gives rotation, then a switch, then flexion.
TEST(ParticipantEmg, SequentialStrategyDrivesFourChannelControlRotationThenFlexion) {
  ParticipantSettings s;
  s.emg.noise_fraction = 0.0;
  const FourChannelSettings c;
  ParticipantBlock block{TacDevice::kEmg4, TacTask::kCursor, 1.0, c.v_max_rad_s};
  ParticipantState person = participant_begin(s, block, 21);
  FourChannelState fc;
  Vec2 phi = Vec2::Zero();
  ParticipantView v;
  v.target_shown = true;
  v.target_key = 1;
  v.target.centre = Vec2(deg_to_rad(40), deg_to_rad(-30));
  v.target.radius = deg_to_rad(6);
  const double dt = 0.01;
  // Sequence of (joint, moving) phases, compressed, and the switches.
  std::vector<int> joints;  // 0 rotation moving, 1 flexion moving
  int switches = 0;
  double entered = -1;
  for (int k = 1; k < 1500 && entered < 0; ++k) {
    const double t = k * dt;
    v.setpoint_rad = phi;
    const ParticipantOutput out = participant_step(s, person, v, t);
    const EmgEnvelopes u = emg_envelopes(s.emg, c, out.emg);
    const FourChannelOutput o = four_channel_step(c, fc, t, u.u1_v, u.u2_v);
    if (o.switched) ++switches;
    phi[o.joint] += o.velocity_rad_s * dt;
    if (std::abs(o.velocity_rad_s) > deg_to_rad(10) && (joints.empty() || joints.back() != o.joint))
      joints.push_back(o.joint);
    if ((phi - v.target.centre).norm() <= v.target.radius &&
        person.phase == ParticipantPhase::kHolding)
      entered = t;
  }
  ASSERT_GE(joints.size(), 2u);
  EXPECT_EQ(joints[0], 0);  // rotation first
  EXPECT_EQ(joints[1], 1);  // then flexion
  EXPECT_GE(switches, 1);
  EXPECT_GT(entered, 0) << "the person reached the target with four-channel control";
  // Velocity control with v_max: the rotation alone takes at least 1.875·D/(f·v_max).
  EXPECT_GT(entered, 1.875 * deg_to_rad(40) / (s.four_channel.peak_speed_fraction * c.v_max_rad_s));
}

TEST(ParticipantEmg, RotationSegmentsNeverSwitchByAccident) {
  // Large rotations only (single-DoF-like targets): the peak stays below U_high, so no switch.
  ParticipantSettings s;
  s.emg.noise_fraction = 0.0;
  const FourChannelSettings c;
  ParticipantBlock block{TacDevice::kEmg4, TacTask::kSingleDof, 1.0, c.v_max_rad_s};
  ParticipantState person = participant_begin(s, block, 4);
  FourChannelState fc;
  Vec2 phi = Vec2::Zero();
  int switches = 0;
  for (int trial = 0; trial < 10; ++trial) {
    ParticipantView v;
    v.target_shown = true;
    v.target_key = trial + 1;
    v.target.centre = Vec2(deg_to_rad(trial % 2 ? -70 : 70), 0);
    v.target.radius = deg_to_rad(3);
    for (int k = 0; k < 600; ++k) {
      const double t = trial * 10.0 + k * 0.01;
      v.setpoint_rad = phi;
      const EmgEnvelopes u = emg_envelopes(s.emg, c, participant_step(s, person, v, t).emg);
      const FourChannelOutput o = four_channel_step(c, fc, t, u.u1_v, u.u2_v);
      switches += o.switched;
      phi[o.joint] += o.velocity_rad_s * 0.01;
    }
  }
  EXPECT_EQ(switches, 0);
}

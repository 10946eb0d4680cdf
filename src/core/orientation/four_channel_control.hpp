#pragma once
// The conventional "four-channel" sEMG velocity control, the clinical reference scheme (thesis
// §3.2, Fig. 3.2). Two electrodes give envelope amplitudes U1, U2 (V):
//  - a channel between U_on and U_high drives the current joint with v = v_max (U − U_on) /
//    (U_high − U_on) (at and above U_high, v_max); U1 turns one way (+), U2 the other (−), and
//    when both are active the stronger channel sets the direction;
//  - a rise from U_on to U_high within t_s (typically 0.8 s) switches from rotation (joint 0) to
//    flexion (joint 1), unless the second mode is disabled (single-DoF test, §5.5.2);
//  - relaxing (both channels below U_on) returns to rotation.
// A channel that is not finite (NaN: not measured, emg_sample_t FLAG_CHANNEL_MISSING) counts as
// below U_on: it drives no velocity and never switches the mode; the other channel works as usual.
// One step per EMG sample; the state is plain and the same inputs give the same outputs.

#include "common/quaternion.hpp"

namespace forearm {

struct FourChannelSettings {
  double u_on_v = 0.1;
  double u_high_v = 0.6;
  double t_s = 0.8;  // fast-rise window of the mode switch
  double v_max_rad_s = deg_to_rad(90.0);
  bool second_mode_enabled = true;
};

struct FourChannelState {
  int joint = 0;                        // 0 rotation (φ1), 1 flexion (φ2)
  double rise_start_s[2] = {NAN, NAN};  // when each channel last crossed U_on upwards
  bool high_reached[2] = {false, false};
};

struct FourChannelOutput {
  int joint = 0;
  double velocity_rad_s = 0.0;  // of that joint
  bool switched = false;        // this sample switched to flexion
  bool relaxed = false;         // both channels below U_on
};

// One EMG sample (u1, u2 in V) at time t_s. The settings must pass validate(): U_high ≤ U_on or a
// non-positive t_s would not fail visibly, only drive v_max at any activation or never switch.
// Whoever sets them checks them once (the tracker when it is made and when it accepts an
// adjustment, the config file's reader, the in-process study), so that the step, run for every
// sample in the real-time loop, never throws.
FourChannelOutput four_channel_step(const FourChannelSettings& settings, FourChannelState& state,
                                    double t_s, double u1_v, double u2_v);

// Throws std::invalid_argument naming the bad field.
void validate(const FourChannelSettings& settings);

// v for one channel's amplitude, without direction (the proportional law).
double four_channel_speed(const FourChannelSettings& settings, double u_v);

}  // namespace forearm

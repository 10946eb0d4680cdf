#pragma once
// Keyboard sEMG emulation, for demonstrating the four-channel control without electrodes: hold
// a key to contract a "muscle", release it to relax. The envelopes are in volts like the
// electrodes' (emg_sample_t), so the tracker's four-channel control (thesis §3.2) uses them as
// it would real ones.
//
//   J  channel 1 (U1: one direction)      K  channel 2 (U2: the other direction)
//   Shift held while pressing: a fast contraction (kFastRiseVPerS), which crosses U_on → U_high
//   within t_s and so switches to the second joint (flexion); a plain hold rises at kRiseVPerS,
//   slower than that window, so it drives the current joint proportionally.
// A held channel rises linearly to kMaxV; a released one falls linearly at kFallVPerS to kRestV
// (a resting muscle is never exactly 0 V). Against the default settings (U_on 0.1 V, U_high
// 0.6 V, t_s 0.8 s) a plain hold takes 1.25 s from U_on to U_high and a fast one 0.1 s.

#include <array>

namespace forearm::viz {

inline constexpr double kKeyboardEmgRestV = 0.02;
inline constexpr double kKeyboardEmgMaxV = 0.8;
inline constexpr double kKeyboardEmgRiseVPerS = 0.4;
inline constexpr double kKeyboardEmgFastRiseVPerS = 5.0;
inline constexpr double kKeyboardEmgFallVPerS = 2.0;

class KeyboardEmg {
 public:
  static constexpr int kChannels = 2;

  // Keys as GLFW key codes (events from the surface); other keys are ignored. Returns whether
  // the key was one of ours.
  bool key_pressed(int glfw_key);
  bool key_released(int glfw_key);

  // Moves the envelopes on by dt seconds (non-positive dt changes nothing) and returns them.
  const std::array<double, kChannels>& advance(double dt_s);

  const std::array<double, kChannels>& envelopes_v() const { return envelope_v_; }
  bool held(int channel) const { return held_[channel]; }

 private:
  std::array<double, kChannels> envelope_v_{kKeyboardEmgRestV, kKeyboardEmgRestV};
  std::array<bool, kChannels> held_{false, false};
  std::array<bool, kChannels> fast_{false, false};
  bool shift_ = false;
};

// The channel (0 or 1) a GLFW key drives, or −1.
int keyboard_emg_channel(int glfw_key);

}  // namespace forearm::viz

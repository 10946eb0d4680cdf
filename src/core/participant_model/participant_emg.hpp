#pragma once
// How the simulated participant produces the two sEMG envelopes of four-channel control (thesis
// §3.2, Fig. 3.2; four_channel_control.hpp) from what they intend. The person is assumed to be
// adjusted to the device (an Ottobock technician set U_on, U_high for them, §6.3.1), so they
// know the thresholds and the proportional law and invert it:
//  - relax:  both channels at the relaxed-muscle baseline (below U_on); the control returns to
//            rotation (joint 0).
//  - drive:  the channel of the wanted direction (U1 turns +, U2 −) at
//            U_on + max(hold margin, (U_high − U_on)·|v| / v_max); the margin keeps the channel
//            above U_on for the whole segment, because dropping below it would relax the control
//            back to rotation in the middle of a flexion (a real user's difficulty too).
//  - switch burst: a fast contraction of the channel of the wanted flexion direction, linear
//            from U_on to burst_peak_factor·U_high in burst_rise_s (≪ t_s), which the control reads
//            as the mode switch to flexion. While it rises it briefly drives rotation, and above
//            U_high flexion at v_max: the artefacts of the real strategy, left in on purpose.
// The sequence of these (rotation, relax, burst, flexion, relax) is the model's strategy
// (participant_model.hpp); this file only shapes the envelopes, with multiplicative noise.

#include "orientation/four_channel_control.hpp"

#include <random>

namespace forearm {

struct ParticipantEmgSettings {
  double baseline_v = 0.02;        // relaxed muscles
  double hold_margin_v = 0.01;     // above U_on while a segment drives
  double burst_rise_s = 0.08;      // U_on → peak
  double burst_peak_factor = 1.3;  // peak = factor · U_high
  double noise_fraction = 0.02;    // SD of the multiplicative envelope noise
};

enum class EmgMode { kRelax, kDrive, kSwitchBurst };
const char* to_string(EmgMode mode);

// What the person does with their muscles now (from participant_step).
struct EmgCommand {
  EmgMode mode = EmgMode::kRelax;
  int joint = 0;           // drive: 0 rotation, 1 flexion (for the record; the control decides)
  int direction = 1;       // +1 (channel 1) or −1 (channel 2)
  double speed_rad_s = 0;  // drive: intended |v|
  double elapsed_s = 0;    // switch_burst: since the burst began
};

struct EmgEnvelopes {
  double u1_v = 0;
  double u2_v = 0;
};

// Envelopes before noise.
EmgEnvelopes emg_envelopes(const ParticipantEmgSettings& settings,
                           const FourChannelSettings& control, const EmgCommand& command);
// With the multiplicative noise, from the caller's generator.
EmgEnvelopes emg_envelopes(const ParticipantEmgSettings& settings,
                           const FourChannelSettings& control, const EmgCommand& command,
                           std::mt19937_64& rng);

// Throws std::invalid_argument naming the bad field.
void validate(const ParticipantEmgSettings& settings);

}  // namespace forearm

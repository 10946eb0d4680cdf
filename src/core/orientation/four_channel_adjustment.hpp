#pragma once
// The adjustment of the four-channel control to a participant (thesis §3.2: U_on, U_high and t_s
// "are adjusted for each user"; §6.3.1: "The adjustment process of the four-channel control was
// taken over by an Ottobock employee"). The thesis does not say how the technician chose the
// values; the procedure and every rule below are ours, written down so a conductor can repeat
// them and see what a proposal came from.
//
// Steps, one after the other, each ended by what the envelopes show (not by a clock):
//  1. rest:     both muscles relaxed for rest_s: mean and SD of each channel's envelope.
//  2. maximal, electrode 1: `repeats` fast contractions as hard as the participant can, each
//               relaxed again; then 3. moderate, electrode 1: `repeats` comfortable contractions
//               at a level they could hold for a while; 4./5. the same for electrode 2.
// A contraction is a stretch of at least min_contraction_s above the detection level
// rest mean + max(detect_k · rest SD, detect_min_v). Its level is the mean of its samples at or
// above 80 % of its peak (its plateau, not the noise on top). A channel's maximal and moderate
// levels are the means over its contractions.
//
// Rules (ours), per channel c, with R = rest mean, M = moderate level, X = maximal level:
//  U_on,c   = max(R + on_k · rest SD, R + on_fraction · (M − R)): above the rest noise, and low
//             enough that a weak effort already moves.
//  U_high,c = M + high_fraction · (X − M): full speed needs more than the comfortable level and
//             less than a maximal one, which nobody holds.
// The control has one pair for both channels (§3.2), so the proposal is U_on = max_c U_on,c (no
// channel drives at rest) and U_high = min_c U_high,c (both reach full speed and the switch).
//  t_s      = clamp(rise_factor · median rise time of the maximal contractions from U_on to U_high,
//             t_s_min, t_s_max): a fast contraction the participant makes switches the mode
//             with room to spare; the thesis' typical value is 0.8 s (§3.2).
// Refused with a reason: a step without contractions within step_timeout_s; the other electrode
// contracting where this one was asked for (electrodes swapped); a clipping amplifier (flagged
// saturated samples or a flat top on the maximal contractions); moderate not clearly below
// maximal; U_high not above U_on; a maximal contraction never reaching U_high.
// One step per EMG sample; plain state, the same inputs give the same result.

#include "orientation/four_channel_control.hpp"

#include <string>
#include <vector>

namespace forearm {

struct FourChannelAdjustmentSettings {
  double rest_s = 3.0;
  int repeats = 3;                 // contractions per maximal and per moderate step
  double step_timeout_s = 30.0;    // a step that sees none of its contractions in this time fails
  double detect_k = 8.0;           // detection level above rest, in rest SDs ...
  double detect_min_v = 0.03;      // ... and at least this far above the rest mean
  double min_contraction_s = 0.2;  // shorter excursions are noise or a twitch
  double on_k = 5.0;               // U_on at least this many rest SDs above the rest mean
  double on_fraction = 0.15;       // U_on at least this share of the way from rest to moderate
  double high_fraction = 0.5;      // U_high this share of the way from moderate to maximal
  double rise_factor = 1.5;        // t_s = this × the median fast rise time ...
  double t_s_min = 0.2, t_s_max = 1.5;  // ... within these bounds
  double min_moderate_ratio = 1.25;     // maximal must be at least this × moderate
  double flat_top_share = 0.2;          // a contraction with more of its samples at its peak clips
  FourChannelSettings base;             // v_max and the second mode are kept from here
};

enum class AdjustmentStep { kRest, kMaximal, kModerate, kProposed, kRefused };
const char* to_string(AdjustmentStep step);

enum class AdjustmentEvent { kNone, kStepDone, kProposed, kRefused };

// The figures one channel's proposal was derived from.
struct ChannelAdjustment {
  double rest_mean_v = 0, rest_sd_v = 0;
  double maximal_v = 0, moderate_v = 0;                     // mean levels over the contractions
  std::vector<double> maximal_levels_v, moderate_levels_v;  // per contraction
  std::vector<double> rise_times_s;  // maximal contractions, U_on → U_high of the proposal
  double u_on_v = 0, u_high_v = 0;   // this channel's own thresholds by the rules
};

struct FourChannelAdjustmentResult {
  bool accepted = false;  // the recording gave a proposal
  std::string reason;     // why not, or the rule summary
  ChannelAdjustment channel[2];
  double rise_time_median_s = 0;
  FourChannelSettings proposal;
};

struct AdjustmentSample {
  double t_s = 0, u_v[2] = {0, 0};
  bool saturated = false;
};

struct FourChannelAdjustmentState {
  AdjustmentStep step = AdjustmentStep::kRest;
  int electrode = 0;  // the channel of a maximal or moderate step
  int index = 0;      // 0 rest, 1..4 the contraction steps
  double step_start_s = NAN;
  int contractions = 0, other_contractions = 0;  // in this step, on this / the other channel
  bool in_contraction[2] = {false, false};
  double contraction_start_s[2] = {NAN, NAN};
  std::vector<AdjustmentSample> samples;      // this step's
  std::vector<AdjustmentSample> recorded[5];  // each finished step's, for the rise times
  FourChannelAdjustmentResult result;
};

void four_channel_adjustment_start(FourChannelAdjustmentState& state);

// One EMG sample (V) at device time t_s; `saturated`: the source flagged it (emg_sample_t
// FLAG_SATURATED). A NaN channel counts as not measured (no contraction). Throws
// std::invalid_argument for bad settings (validate()).
AdjustmentEvent four_channel_adjustment_step(const FourChannelAdjustmentSettings& settings,
                                             FourChannelAdjustmentState& state, double t_s,
                                             double u1_v, double u2_v, bool saturated = false);

// What to do now, for the participant and the conductor ("electrode 1: contract fast and as hard
// as you can, then relax (2 of 3)").
std::string four_channel_adjustment_guidance(const FourChannelAdjustmentSettings& settings,
                                             const FourChannelAdjustmentState& state);
// Progress: steps done of the total (5).
int four_channel_adjustment_steps_done(const FourChannelAdjustmentState& state);
constexpr int kFourChannelAdjustmentSteps = 5;

// The proposal from a full set of recordings (used by the step function; public so a recording
// can be re-evaluated with other rules). recorded: rest, max 1, moderate 1, max 2, moderate 2.
FourChannelAdjustmentResult four_channel_adjustment_propose(
    const FourChannelAdjustmentSettings& settings,
    const std::vector<AdjustmentSample> (&recorded)[5]);

// Throws std::invalid_argument naming the bad field.
void validate(const FourChannelAdjustmentSettings& settings);

}  // namespace forearm

#include "participant_model/participant_emg.hpp"

#include "common/enum_names.hpp"

#include "participant_model/participant_random.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace forearm {

constexpr EnumNames<EmgMode, 3> kEmgModeNames{{{EmgMode::kRelax, "relax"},
                                               {EmgMode::kDrive, "drive"},
                                               {EmgMode::kSwitchBurst, "switch_burst"}}};

const char* to_string(EmgMode mode) { return enum_name(kEmgModeNames, mode); }

EmgEnvelopes emg_envelopes(const ParticipantEmgSettings& s, const FourChannelSettings& c,
                           const EmgCommand& cmd) {
  double active = s.baseline_v;
  switch (cmd.mode) {
    case EmgMode::kRelax:
      return {s.baseline_v, s.baseline_v};
    case EmgMode::kDrive: {
      const double span = c.u_high_v - c.u_on_v;
      const double level = span * std::max(0.0, cmd.speed_rad_s) / c.v_max_rad_s;
      active = c.u_on_v + std::max(s.hold_margin_v, level);
      break;
    }
    case EmgMode::kSwitchBurst: {
      const double peak = s.burst_peak_factor * c.u_high_v;
      const double x = std::clamp(cmd.elapsed_s / s.burst_rise_s, 0.0, 1.0);
      // Starts just above U_on so that the rise is timed from the first sample (§3.2).
      active = c.u_on_v + s.hold_margin_v + (peak - c.u_on_v - s.hold_margin_v) * x;
      break;
    }
  }
  return cmd.direction >= 0 ? EmgEnvelopes{active, s.baseline_v}
                            : EmgEnvelopes{s.baseline_v, active};
}

EmgEnvelopes emg_envelopes(const ParticipantEmgSettings& s, const FourChannelSettings& c,
                           const EmgCommand& cmd, std::mt19937_64& rng) {
  EmgEnvelopes e = emg_envelopes(s, c, cmd);
  e.u1_v = std::max(0.0, e.u1_v * (1.0 + s.noise_fraction * participant_normal(rng)));
  e.u2_v = std::max(0.0, e.u2_v * (1.0 + s.noise_fraction * participant_normal(rng)));
  return e;
}

void validate(const ParticipantEmgSettings& s) {
  auto need = [](bool ok, const char* field, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("participant: emg.") + field + " " + what);
  };
  need(s.baseline_v >= 0.0, "baseline_v", "must be >= 0");
  need(s.hold_margin_v > 0.0, "hold_margin_v", "must be > 0");
  need(s.burst_rise_s > 0.0, "burst_rise_s", "must be > 0");
  need(s.burst_peak_factor > 1.0, "burst_peak_factor", "must be > 1 (the burst must pass U_high)");
  need(s.noise_fraction >= 0.0 && s.noise_fraction < 0.5, "noise_fraction", "must be in [0, 0.5)");
}

}  // namespace forearm

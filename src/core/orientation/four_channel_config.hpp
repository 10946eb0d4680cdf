#pragma once
// A participant's four-channel sEMG parameters (thesis §3.2: U_on, U_high, t_s, v_max are set per
// user by the prosthetist) in a small JSON file:
//   {"u_on_v": 0.1, "u_high_v": 0.6, "t_s": 0.8, "v_max_deg_s": 90, "second_mode": true}
// Missing fields keep their defaults; a wrong one is an error naming the file and the field.
// The live adjustment (four_channel_adjustment.hpp) saves its accepted thresholds in the same
// format, so the file it writes is the next session's --emg-config; it adds an "adjustment"
// record (the rule and the levels measured, per channel) that loading ignores.

#include "orientation/four_channel_adjustment.hpp"
#include "orientation/four_channel_control.hpp"

#include <string>

namespace forearm {

FourChannelSettings load_four_channel_config(const std::string& path,
                                             FourChannelSettings defaults = {});

// The same fields from JSON text (e.g. a conductor's changes of a proposal, {"u_on_v": 0.12});
// errors name `where` and the field. "" changes nothing.
FourChannelSettings parse_four_channel_config(const std::string& text, const std::string& where,
                                              FourChannelSettings defaults = {});

// The conductor's changes of an adjustment's proposal (EMG_ADJUST_ACCEPT's argument: "" for the
// proposal as it is, or a JSON object with any of u_on_v, u_high_v, t_s) applied to `proposal`.
// The result must be usable as the control's one threshold pair: every value finite,
// 0 < U_on < U_high, t_s > 0; anything else, or another field, throws std::runtime_error
// "<where>: <field>: <what was expected>".
FourChannelSettings apply_adjustment_changes(const std::string& changes, const std::string& where,
                                             const FourChannelSettings& proposal);
// The same checks on settings already assembled; throws std::invalid_argument naming the field.
void validate_adjustment(const FourChannelSettings& settings);

// Writes all fields (atomically: a reader never sees half a file); `note` (e.g. what the values
// were derived from) goes into a "source" field and `adjustment` (the procedure's result the
// values came from, if any) into an "adjustment" record, both ignored by loading. Throws
// std::runtime_error naming the path.
void save_four_channel_config(const std::string& path, const FourChannelSettings& settings,
                              const std::string& note = "",
                              const FourChannelAdjustmentResult* adjustment = nullptr);

}  // namespace forearm

#pragma once
// A participant's four-channel sEMG parameters (thesis §3.2: U_on, U_high, t_s, v_max are set per
// user by the prosthetist) in a small JSON file:
//   {"u_on_v": 0.1, "u_high_v": 0.6, "t_s": 0.8, "v_max_deg_s": 90, "second_mode": true}
// Missing fields keep their defaults; a wrong one is an error naming the file and the field.
// The live adjustment (four_channel_adjustment.hpp) saves its accepted thresholds in the same
// format, so the file it writes is the next session's --emg-config.

#include "orientation/four_channel_control.hpp"

#include <string>

namespace forearm {

FourChannelSettings load_four_channel_config(const std::string& path,
                                             FourChannelSettings defaults = {});

// The same fields from JSON text (e.g. a conductor's changes of a proposal, {"u_on_v": 0.12});
// errors name `where` and the field. "" changes nothing.
FourChannelSettings parse_four_channel_config(const std::string& text, const std::string& where,
                                              FourChannelSettings defaults = {});

// Writes all fields (atomically: a reader never sees half a file); `note` (e.g. what the values
// were derived from) goes into a "source" field that loading ignores. Throws std::runtime_error
// naming the path.
void save_four_channel_config(const std::string& path, const FourChannelSettings& settings,
                              const std::string& note = "");

}  // namespace forearm

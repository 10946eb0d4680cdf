#pragma once
// A participant's four-channel sEMG parameters (thesis §3.2: U_on, U_high, t_s, v_max are set per
// user by the prosthetist) in a small JSON file:
//   {"u_on_v": 0.1, "u_high_v": 0.6, "t_s": 0.8, "v_max_deg_s": 90, "second_mode": true}
// Missing fields keep their defaults; a wrong one is an error naming the file and the field.

#include "orientation/four_channel_control.hpp"

#include <string>

namespace forearm {

FourChannelSettings load_four_channel_config(const std::string& path,
                                             FourChannelSettings defaults = {});

}  // namespace forearm

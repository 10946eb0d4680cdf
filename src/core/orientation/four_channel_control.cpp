#include "orientation/four_channel_control.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace forearm {

void validate(const FourChannelSettings& s) {
  if (!(s.u_on_v >= 0.0)) throw std::invalid_argument("four-channel control: u_on_v must be >= 0");
  if (!(s.u_high_v > s.u_on_v))
    throw std::invalid_argument("four-channel control: u_high_v must exceed u_on_v");
  if (!(s.t_s > 0.0)) throw std::invalid_argument("four-channel control: t_s must be positive");
  if (!(s.v_max_rad_s > 0.0))
    throw std::invalid_argument("four-channel control: v_max_rad_s must be positive");
}

double four_channel_speed(const FourChannelSettings& s, double u) {
  if (!(u > s.u_on_v)) return 0.0;
  if (u >= s.u_high_v) return s.v_max_rad_s;
  return s.v_max_rad_s * (u - s.u_on_v) / (s.u_high_v - s.u_on_v);
}

FourChannelOutput four_channel_step(const FourChannelSettings& s, FourChannelState& st, double t,
                                    double u1, double u2) {
  FourChannelOutput out;
  const double u[2] = {std::isfinite(u1) ? u1 : 0.0, std::isfinite(u2) ? u2 : 0.0};
  for (int c = 0; c < 2; ++c) {
    if (u[c] > s.u_on_v) {
      if (std::isnan(st.rise_start_s[c])) {
        st.rise_start_s[c] = t;
        st.high_reached[c] = false;
      }
      // A fast contraction: U_on to U_high within t_s switches to the second joint.
      if (!st.high_reached[c] && u[c] >= s.u_high_v) {
        st.high_reached[c] = true;
        if (s.second_mode_enabled && st.joint == 0 && t - st.rise_start_s[c] <= s.t_s) {
          st.joint = 1;
          out.switched = true;
        }
      }
    } else {
      st.rise_start_s[c] = NAN;
      st.high_reached[c] = false;
    }
  }
  out.relaxed = !(u[0] > s.u_on_v) && !(u[1] > s.u_on_v);
  if (out.relaxed) st.joint = 0;
  const int stronger = u[0] >= u[1] ? 0 : 1;
  out.velocity_rad_s = (stronger == 0 ? 1.0 : -1.0) * four_channel_speed(s, u[stronger]);
  out.joint = st.joint;
  return out;
}

}  // namespace forearm

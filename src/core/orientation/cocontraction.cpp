#include "orientation/cocontraction.hpp"

namespace forearm {

bool cocontraction_step(const CoContractionSettings& s, CoContractionState& st, double t, double u1,
                        double u2) {
  const double u[2] = {u1, u2};
  bool both_low = true;
  for (int c = 0; c < 2; ++c) {
    if (u[c] > s.threshold_v) {
      both_low = false;
      if (std::isnan(st.rise_s[c])) st.rise_s[c] = t;
    } else {
      st.rise_s[c] = NAN;
    }
  }
  if (both_low) st.armed = true;
  if (!st.armed || std::isnan(st.rise_s[0]) || std::isnan(st.rise_s[1])) return false;
  if (std::abs(st.rise_s[0] - st.rise_s[1]) > s.window_s) return false;
  if (t - st.last_event_s < s.refractory_s) return false;
  st.last_event_s = t;
  st.armed = false;
  return true;
}

}  // namespace forearm

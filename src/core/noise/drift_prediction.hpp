#pragma once
// Drift expected from white sensor noise (thesis eq. 3.6, 3.15–3.16, 5.4–5.5, 6.2):
//   σθ(t) = ARW·√t,   σv(t) = VRW·√t,   σs(t) = VRW·t^{3/2}/√3.
// And the same when the bias was removed with the mean of one preceding bin of length T_b
// (thesis §6.1.2, §6.2.3): that mean carries white noise of σ = RW/√T_b, which adds a linear
// drift, so σθ(t) = ARW·√(t + t²/T_b) and σv(t) = VRW·√(t + t²/T_b),
// σs(t) = VRW·√(t³/3 + t⁴/(4 T_b)). At t = T_b the first two are √2 × eq. 5.4 — the size of the
// factor ~1.5 the thesis observed (§6.1.5).

#include <cmath>

namespace forearm {

inline double predicted_angle_std(double arw, double t_s) { return arw * std::sqrt(t_s); }
inline double predicted_velocity_std(double vrw, double t_s) { return vrw * std::sqrt(t_s); }
inline double predicted_position_std(double vrw, double t_s) {
  return vrw * std::pow(t_s, 1.5) / std::sqrt(3.0);
}

inline double predicted_rw_std_with_bias_bin(double rw, double t_s, double bias_bin_s) {
  return rw * std::sqrt(t_s + t_s * t_s / bias_bin_s);
}
inline double predicted_position_std_with_bias_bin(double vrw, double t_s, double bias_bin_s) {
  return vrw * std::sqrt(t_s * t_s * t_s / 3.0 + t_s * t_s * t_s * t_s / (4.0 * bias_bin_s));
}

}  // namespace forearm

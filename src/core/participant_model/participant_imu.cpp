#include "participant_model/participant_imu.hpp"

#include "participant_model/participant_random.hpp"

#include <algorithm>
#include <cmath>

namespace forearm {

ForearmAngles forearm_angles_for_intent(const Vec2& delta_phi, double gain) {
  return {delta_phi.x() / gain, -delta_phi.y() / gain};
}

Quat forearm_rotation(const ForearmAngles& a) { return rot_z(a.yaw_rad) * rot_y(a.pitch_rad); }

TremorState tremor_begin(const ParticipantTremorSettings& s, std::mt19937_64& rng) {
  TremorState st;
  for (int axis = 0; axis < 2; ++axis)
    for (int i = 0; i < kTremorComponents; ++i) {
      st.freq_hz[axis][i] =
          s.freq_min_hz + (s.freq_max_hz - s.freq_min_hz) * participant_uniform(rng);
      st.phase_rad[axis][i] = 2.0 * kPi * participant_uniform(rng);
    }
  return st;
}

ForearmAngles tremor_at(const ParticipantTremorSettings& s, const TremorState& st, double t) {
  // Each sinusoid has RMS amplitude/√2; n of them with independent phases add in power.
  const double amplitude = s.rms_rad * std::sqrt(2.0 / kTremorComponents);
  double v[2] = {0, 0};
  for (int axis = 0; axis < 2; ++axis)
    for (int i = 0; i < kTremorComponents; ++i)
      v[axis] += amplitude * std::sin(2.0 * kPi * st.freq_hz[axis][i] * t + st.phase_rad[axis][i]);
  return {v[0], v[1]};
}

double tremor_rate_rms(const ParticipantTremorSettings& s, const TremorState& st) {
  const double amplitude = s.rms_rad * std::sqrt(2.0 / kTremorComponents);
  double power = 0;
  for (int axis = 0; axis < 2; ++axis)
    for (int i = 0; i < kTremorComponents; ++i) {
      const double peak = amplitude * 2.0 * kPi * st.freq_hz[axis][i];
      power += 0.5 * peak * peak;
    }
  return std::sqrt(power);
}

ForearmAngles alignment_pose(int step_done) {
  if (step_done == 0) return {0.0, 0.5 * kPi};  // vertical, hand down
  return {0.0, 0.0};                            // horizontal, pointing forward (neutral)
}

ForearmAngles forearm_move_at(const ForearmMove& m, double t_s) {
  const double tau = m.duration_s > 0 ? std::clamp((t_s - m.start_s) / m.duration_s, 0.0, 1.0)
                                      : (t_s < m.start_s ? 0.0 : 1.0);
  const double s = tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau));  // minimum jerk
  return {m.from.yaw_rad + s * (m.to.yaw_rad - m.from.yaw_rad),
          m.from.pitch_rad + s * (m.to.pitch_rad - m.from.pitch_rad)};
}

}  // namespace forearm

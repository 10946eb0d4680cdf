#include "core/participant_imu.hpp"

#include "core/participant_random.hpp"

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
      st.freq_hz[axis][i] = s.freq_min_hz + (s.freq_max_hz - s.freq_min_hz) * participant_uniform(rng);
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

}  // namespace forearm

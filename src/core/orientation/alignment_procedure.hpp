#pragma once
// The guided sensor-to-forearm alignment (thesis §5.3.2, Fig. 5.6) as a per-sample state
// machine: the participant moves the forearm vertical (hand down) and holds it, then horizontal;
// each pose is captured once the forearm, having moved into it, has been still for hold_s, the
// second only when its gravity direction differs from the first by min_separation_deg. Without
// the motion a participant who waited a moment in the horizontal before going vertical would
// have the horizontal taken as the vertical pose, and a wrong alignment accepted. Then
// align_forearm() (eq. 5.15-5.16) builds A_SB or refuses with the reason. guidance() says what to
// do next.

#include "orientation/forearm_alignment.hpp"

#include <string>

namespace forearm {

struct AlignmentProcedureSettings {
  double hold_s = 1.5;
  double still_rms_rad_s = deg_to_rad(3.0);  // a person holding still, not a sensor at rest
  double min_separation_deg = 45.0;
  AlignmentSettings alignment;
};

enum class AlignmentEvent { kNone, kPoseCaptured, kAccepted, kRefused };

struct AlignmentProcedureState {
  int poses_captured = 0;  // 0: vertical next, 1: horizontal next, 2: finished
  AlignmentPose poses[2];
  // The forearm must move before a pose is captured: into the first pose (a forearm held
  // horizontal when the procedure starts is not "vertical"), and between the two.
  bool need_motion = true;
  // The current still window.
  double window_s = 0.0;
  Vec3 accel_sum = Vec3::Zero();
  double gyro_sq_sum = 0.0;
  int64_t window_n = 0;
  AlignmentResult result;
};

AlignmentEvent alignment_step(const AlignmentProcedureSettings& settings,
                              AlignmentProcedureState& state, const Vec3& gyro_rad_s,
                              const Vec3& accel_m_s2, double dt_s);

std::string alignment_guidance(const AlignmentProcedureState& state);

}  // namespace forearm

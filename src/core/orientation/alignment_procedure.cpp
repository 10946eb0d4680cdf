#include "orientation/alignment_procedure.hpp"

#include <algorithm>
#include <cmath>

namespace forearm {

AlignmentEvent alignment_step(const AlignmentProcedureSettings& s, AlignmentProcedureState& st,
                              const Vec3& gyro, const Vec3& accel, double dt) {
  if (st.poses_captured >= 2 || !(dt > 0)) return AlignmentEvent::kNone;
  const double rms_sample = gyro.norm();
  if (rms_sample > 2.0 * s.still_rms_rad_s) {  // clearly moving: start the window again
    st.need_motion = false;
    st.window_s = 0;
    st.accel_sum.setZero();
    st.gyro_sq_sum = 0;
    st.window_n = 0;
    return AlignmentEvent::kNone;
  }
  if (st.need_motion) return AlignmentEvent::kNone;
  st.window_s += dt;
  st.accel_sum += accel;
  st.gyro_sq_sum += gyro.squaredNorm();
  ++st.window_n;
  if (st.window_s < s.hold_s) return AlignmentEvent::kNone;

  AlignmentPose pose{st.accel_sum / double(st.window_n),
                     std::sqrt(st.gyro_sq_sum / double(st.window_n)), st.window_s};
  st.window_s = 0;
  st.accel_sum.setZero();
  st.gyro_sq_sum = 0;
  st.window_n = 0;
  if (pose.rms_gyro_rad_s > s.still_rms_rad_s)
    return AlignmentEvent::kNone;  // not still enough yet
  if (st.poses_captured == 1) {
    const double apart = rad_to_deg(std::acos(
        std::clamp(pose.mean_accel_m_s2.normalized().dot(st.poses[0].mean_accel_m_s2.normalized()),
                   -1.0, 1.0)));
    if (apart < s.min_separation_deg) return AlignmentEvent::kNone;  // still in the first pose
  }
  st.poses[st.poses_captured++] = pose;
  st.need_motion = true;
  if (st.poses_captured < 2) return AlignmentEvent::kPoseCaptured;
  st.result = align_forearm(st.poses[0], st.poses[1], s.alignment);
  return st.result.accepted ? AlignmentEvent::kAccepted : AlignmentEvent::kRefused;
}

std::string alignment_guidance(const AlignmentProcedureState& st) {
  switch (st.poses_captured) {
    case 0:
      return "alignment 1/2: move the forearm vertical, hand down, and hold it still";
    case 1:
      return "alignment 2/2: now hold the forearm horizontal, elbow bent 90 degrees, still";
    default:
      return st.result.accepted ? "alignment done" : "alignment refused: " + st.result.reason;
  }
}

}  // namespace forearm

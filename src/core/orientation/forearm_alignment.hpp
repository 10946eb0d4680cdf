#pragma once
// Sensor-to-forearm alignment from two static poses (thesis §5.3.2 "Sensor Position Estimation",
// eq. 5.15-5.16). The participant holds the forearm vertical, hand down, then horizontal with the
// elbow-flexion axis horizontal; the mean specific force of each pose gives the forearm's x and z
// axes in S (at rest the accelerometer reads +g up, eq. 3.1):
//   vertical, hand down:  up = −x  →  S e_x = −ā_v / |ā_v|
//   horizontal:           up = +z  →  S e_z = +ā_h / |ā_h|
// The thesis renormalises only y = z × x (5.15); here the result is a proper rotation: x is kept
// (it is what the control law tracks), y = normalise(z × x), z = x × y, A_SB = (x y z) (5.16).
// The quality is reported, and a bad alignment is refused with the reason.

#include "common/quaternion.hpp"

#include <string>

namespace forearm {

struct AlignmentPose {
  Vec3 mean_accel_m_s2 = Vec3::Zero();
  double rms_gyro_rad_s = 0.0;  // stillness over the pose
  double duration_s = 0.0;
};

struct AlignmentSettings {
  double max_axis_error_deg = 20.0;  // |angle(x, z) − 90°| allowed
  double max_rms_gyro_rad_s = deg_to_rad(3.0);
  double min_duration_s = 1.0;
  double g = kStandardGravity;
  double max_gravity_error = 0.1;  // |‖ā‖ − g| / g allowed: the pose was not static
};

struct AlignmentResult {
  bool accepted = false;
  std::string reason;            // "ok" or why it was refused
  Quat q_sb = Quat::Identity();  // A_SB as a quaternion (maps B to S)
  Mat3 a_sb = Mat3::Identity();
  double axis_angle_deg = 0.0;  // between the measured x and z (ideal 90)
};

AlignmentResult align_forearm(const AlignmentPose& vertical_hand_down,
                              const AlignmentPose& horizontal,
                              const AlignmentSettings& settings = {});

}  // namespace forearm

#pragma once
// Orientation-based 2-DoF wrist control (thesis §5.3.2, eq. 5.17-5.21).
//
// At activation time t_a the tracker stores q(t_a) and the set-point φ0 in effect. Afterwards
// the forearm axis e_x, expressed in the forearm frame at activation B_a, gives the set-points:
//   q_SaS   = q(t_a)⁻¹ q(t)                         (5.17)
//   S e_x   = A_SB (1, 0, 0)ᵀ                       (5.18)
//   Sa e_x  = q_SaS (S e_x) q_SaS*                  (5.19)
//   Ba e_x  = A_SB⁻¹ Sa e_x                         (5.20)
//   (φ1, φ2) = k (y, z of Ba e_x) + (φ1,0, φ2,0)     (5.21)
// φ1 is pronation/supination (rotation about the forearm's z moves it), φ2 flexion/extension
// (rotation about y). With k = 5, 90° of wrist motion needs asin(π/10) = 18.3° of forearm
// rotation and the sensitivity k·cos falls to 4.75 there (Fig. 5.8).

#include "common/quaternion.hpp"

#include <string>

namespace forearm {

struct JointLimits {
  Vec2 min_rad{deg_to_rad(-90.0), deg_to_rad(-90.0)};
  Vec2 max_rad{deg_to_rad(90.0), deg_to_rad(90.0)};
};

struct OrientationControlSettings {
  double gain = 5.0;           // k of eq. 5.21
  bool rotation_only = false;  // single-DoF task: φ2 held at zero (§5.5.2)
  JointLimits limits;
};

// What eq. 5.17-5.21 needs to remember from t_a.
struct Activation {
  Quat q_ns_at_activation = Quat::Identity();
  Vec2 phi0_rad = Vec2::Zero();
};

// When the participant may switch the control mode during a trial (§5.5: each attempt starts
// with one activation; switching off or re-referencing mid-attempt would change what CT and PE
// measure). The tracker enforces it, the task announces and records it (metrics.json).
enum class ClutchRule {
  kOneActivationPerTrial,  // §5.5: the default
  kFree,                   // the participant may switch off and re-activate during a trial
};
const char* to_string(ClutchRule rule);
// Throws std::invalid_argument naming the accepted names ("one-activation-per-trial", "free").
ClutchRule parse_clutch_rule(const std::string& name);

// Ba e_x of eq. 5.20: the current forearm axis in the forearm frame at activation.
// q_sb maps forearm coordinates to sensor coordinates (A_SB of eq. 5.16).
Vec3 forearm_axis_in_activation_frame(const Quat& q_sb, const Quat& q_ns_at_activation,
                                      const Quat& q_ns_now);

// Set-points of eq. 5.21 for the current orientation, clamped to the joint limits.
Vec2 orientation_setpoint(const OrientationControlSettings& settings, const Quat& q_sb,
                          const Activation& activation, const Quat& q_ns_now);

// Each component clamped into [min, max]; set-points never leave the joint limits (safety).
Vec2 clamp_to_limits(const Vec2& phi_rad, const JointLimits& limits);

}  // namespace forearm

#pragma once
// The virtual prosthesis' wrist joints between set-point and displayed angle. Instantaneous by
// default, as in the thesis; optionally a physical wrist: speed and acceleration limits and a
// first- or second-order lag — the missing inertial behaviour the thesis names as its main
// limitation (§7). Joint limits are always applied.

#include "orientation/orientation_control.hpp"

namespace forearm {

struct JointDynamicsSettings {
  enum class Model { kInstantaneous, kFirstOrder, kSecondOrder };
  Model model = Model::kInstantaneous;
  double time_constant_s = 0.1;       // first order
  double natural_frequency_hz = 3.0;  // second order
  double damping_ratio = 0.8;
  double max_speed_rad_s = INFINITY;  // applied after the lag
  double max_accel_rad_s2 = INFINITY;
  JointLimits limits;
};

struct JointDynamicsState {
  Vec2 angle_rad = Vec2::Zero();
  Vec2 speed_rad_s = Vec2::Zero();
};

// Advances both joints by dt towards the set-point; returns the new angles.
Vec2 joint_dynamics_step(const JointDynamicsSettings& settings, JointDynamicsState& state,
                         const Vec2& setpoint_rad, double dt_s);

}  // namespace forearm

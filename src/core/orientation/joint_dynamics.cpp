#include "orientation/joint_dynamics.hpp"

#include <algorithm>
#include <cmath>

namespace forearm {

Vec2 joint_dynamics_step(const JointDynamicsSettings& s, JointDynamicsState& st,
                         const Vec2& target_in, double dt) {
  const Vec2 target = clamp_to_limits(target_in, s.limits);
  if (!(dt > 0.0)) return st.angle_rad;
  if (s.model == JointDynamicsSettings::Model::kInstantaneous && std::isinf(s.max_speed_rad_s) &&
      std::isinf(s.max_accel_rad_s2)) {
    st.angle_rad = target;  // the thesis' virtual prosthesis
    st.speed_rad_s.setZero();
    return st.angle_rad;
  }
  for (int j = 0; j < 2; ++j) {
    double speed = 0.0;  // the speed the model asks for
    switch (s.model) {
      case JointDynamicsSettings::Model::kInstantaneous:
        speed = (target[j] - st.angle_rad[j]) / dt;
        break;
      case JointDynamicsSettings::Model::kFirstOrder: {
        // Exact discretisation of τ ẋ = u − x over dt.
        const double a = 1.0 - std::exp(-dt / s.time_constant_s);
        speed = a * (target[j] - st.angle_rad[j]) / dt;
        break;
      }
      case JointDynamicsSettings::Model::kSecondOrder: {
        const double wn = 2 * kPi * s.natural_frequency_hz;
        const double accel =
            wn * wn * (target[j] - st.angle_rad[j]) - 2 * s.damping_ratio * wn * st.speed_rad_s[j];
        speed = st.speed_rad_s[j] + accel * dt;  // semi-implicit Euler: stable for wn·dt < 2
        break;
      }
    }
    // Acceleration, then speed limits; an instantaneous joint with no limits lands on the target.
    const double max_dv = s.max_accel_rad_s2 * dt;
    speed = std::clamp(speed, st.speed_rad_s[j] - max_dv, st.speed_rad_s[j] + max_dv);
    speed = std::clamp(speed, -s.max_speed_rad_s, s.max_speed_rad_s);
    double next = st.angle_rad[j] + speed * dt;
    const double clamped = std::clamp(next, s.limits.min_rad[j], s.limits.max_rad[j]);
    if (clamped != next) speed = 0.0;  // a joint at its stop stops
    st.angle_rad[j] = clamped;
    st.speed_rad_s[j] = speed;
  }
  return st.angle_rad;
}

}  // namespace forearm

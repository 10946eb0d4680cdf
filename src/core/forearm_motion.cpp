#include "core/forearm_motion.hpp"

#include <algorithm>
#include <stdexcept>

namespace forearm {
namespace {

// Minimum-jerk position and velocity fraction for τ in [0, 1]: s = 10τ³ − 15τ⁴ + 6τ⁵.
void minimum_jerk(double tau, double& s, double& ds_dtau) {
  const double t2 = tau * tau, t3 = t2 * tau;
  s = t3 * (10.0 - 15.0 * tau + 6.0 * t2);
  ds_dtau = t2 * (30.0 - 60.0 * tau + 30.0 * t2);
}

}  // namespace

ForearmState forearm_motion_at(const MotionScript& script, double t_s) {
  ForearmState out;
  Vec3 angles = Vec3::Zero();  // ψ, θ, ρ
  Vec3 rates = Vec3::Zero();
  const auto& kf = script.keyframes;
  if (!kf.empty()) {
    if (t_s <= kf.front().t_s) {
      angles = {kf.front().yaw_rad, kf.front().pitch_rad, kf.front().roll_rad};
    } else if (t_s >= kf.back().t_s) {
      angles = {kf.back().yaw_rad, kf.back().pitch_rad, kf.back().roll_rad};
    } else {
      const auto next = std::upper_bound(kf.begin(), kf.end(), t_s,
                                         [](double t, const MotionKeyframe& k) { return t < k.t_s; });
      const MotionKeyframe& b = *next;
      const MotionKeyframe& a = *(next - 1);
      const double span = b.t_s - a.t_s;
      double s, ds;
      minimum_jerk((t_s - a.t_s) / span, s, ds);
      const Vec3 from(a.yaw_rad, a.pitch_rad, a.roll_rad);
      const Vec3 to(b.yaw_rad, b.pitch_rad, b.roll_rad);
      angles = from + s * (to - from);
      rates = (ds / span) * (to - from);
    }
  }
  out.yaw_rad = angles.x();
  out.pitch_rad = angles.y();
  out.roll_rad = angles.z();
  const Quat qz = rot_z(angles.x()), qy = rot_y(angles.y()), qx = rot_x(angles.z());
  out.q_nb = (script.q_nb0 * qz * qy * qx).normalized();
  // Body rate of the z-y-x sequence: each angle rate seen through the rotations after it.
  out.omega_b_rad_s = qx.conjugate() * (qy.conjugate() * Vec3(0, 0, rates.x()) +
                                        Vec3(0, rates.y(), 0)) +
                      Vec3(rates.z(), 0, 0);
  return out;
}

MotionScript demo_motion_script(double duration_s, double rest_s) {
  if (duration_s <= rest_s) throw std::invalid_argument("demo motion: duration must exceed the rest");
  MotionScript script;
  script.name = "demo";
  const double d = deg_to_rad(1.0);
  // (fraction of the moving time, ψ, θ, ρ) in degrees.
  const double moves[][4] = {
      {0.00, 0, 0, 0},     {0.14, 12, 0, 0},   {0.22, 12, 0, 0},  {0.36, -10, 0, 0},
      {0.44, -10, -9, 0},  {0.56, 0, 9, 0},    {0.64, 0, 0, 30},  {0.74, 0, 0, -20},
      {0.86, 8, 6, 10},    {1.00, 0, 0, 0},
  };
  const double moving = duration_s - rest_s;
  for (const auto& m : moves) {
    script.keyframes.push_back({rest_s + m[0] * moving, m[1] * d, m[2] * d, m[3] * d});
  }
  return script;
}

}  // namespace forearm

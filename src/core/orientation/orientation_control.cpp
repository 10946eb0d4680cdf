#include "orientation/orientation_control.hpp"

#include "common/enum_names.hpp"

#include <stdexcept>

namespace forearm {

constexpr EnumNames<ClutchRule, 2> kClutchRuleNames{
    {{ClutchRule::kOneActivationPerTrial, "one-activation-per-trial"},
     {ClutchRule::kFree, "free"}}};

const char* to_string(ClutchRule rule) { return enum_name(kClutchRuleNames, rule); }

ClutchRule parse_clutch_rule(const std::string& name) {
  if (const std::optional<ClutchRule> r = enum_from_name(kClutchRuleNames, name)) return *r;
  throw std::invalid_argument("clutch rule '" + name +
                              "': expected one-activation-per-trial (thesis §5.5) or free");
}

Vec3 forearm_axis_in_activation_frame(const Quat& q_sb, const Quat& q_ns_at_activation,
                                      const Quat& q_ns_now) {
  const Quat q_sa_s = q_ns_at_activation.conjugate() * q_ns_now;  // (5.17)
  const Vec3 e_x_s = q_sb * Vec3::UnitX();                        // (5.18)
  const Vec3 e_x_sa = q_sa_s * e_x_s;                             // (5.19)
  return q_sb.conjugate() * e_x_sa;                               // (5.20)
}

Vec2 orientation_setpoint(const OrientationControlSettings& settings, const Quat& q_sb,
                          const Activation& activation, const Quat& q_ns_now) {
  const Vec3 e_x_ba =
      forearm_axis_in_activation_frame(q_sb, activation.q_ns_at_activation, q_ns_now);
  Vec2 phi = settings.gain * Vec2(e_x_ba.y(), e_x_ba.z()) + activation.phi0_rad;  // (5.21)
  if (settings.rotation_only) phi.y() = 0.0;
  return clamp_to_limits(phi, settings.limits);
}

Vec2 clamp_to_limits(const Vec2& phi_rad, const JointLimits& limits) {
  return phi_rad.cwiseMax(limits.min_rad).cwiseMin(limits.max_rad);
}

}  // namespace forearm

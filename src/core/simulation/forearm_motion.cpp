#include "simulation/forearm_motion.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>

namespace forearm {
namespace {

// Minimum-jerk position fraction for τ in [0, 1], s = 10τ³ − 15τ⁴ + 6τ⁵, and its first two
// derivatives by τ.
void minimum_jerk(double tau, double& s, double& ds_dtau, double& d2s_dtau2) {
  const double t2 = tau * tau, t3 = t2 * tau;
  s = t3 * (10.0 - 15.0 * tau + 6.0 * t2);
  ds_dtau = t2 * (30.0 - 60.0 * tau + 30.0 * t2);
  d2s_dtau2 = tau * (60.0 - 180.0 * tau + 120.0 * t2);
}

}  // namespace

ForearmState forearm_motion_at(const MotionScript& script, double t_s) {
  ForearmState out;
  Vec3 angles = Vec3::Zero();  // ψ, θ, ρ
  Vec3 rates = Vec3::Zero(), accels = Vec3::Zero();
  const auto& kf = script.keyframes;
  if (!kf.empty()) {
    if (t_s <= kf.front().t_s) {
      angles = {kf.front().yaw_rad, kf.front().pitch_rad, kf.front().roll_rad};
      out.elbow_n_m = kf.front().elbow_n_m;
    } else if (t_s >= kf.back().t_s) {
      angles = {kf.back().yaw_rad, kf.back().pitch_rad, kf.back().roll_rad};
      out.elbow_n_m = kf.back().elbow_n_m;
    } else {
      const auto next = std::upper_bound(
          kf.begin(), kf.end(), t_s, [](double t, const MotionKeyframe& k) { return t < k.t_s; });
      const MotionKeyframe& b = *next;
      const MotionKeyframe& a = *(next - 1);
      const double span = b.t_s - a.t_s;
      double s, ds, d2s;
      minimum_jerk((t_s - a.t_s) / span, s, ds, d2s);
      const Vec3 from(a.yaw_rad, a.pitch_rad, a.roll_rad);
      const Vec3 to(b.yaw_rad, b.pitch_rad, b.roll_rad);
      angles = from + s * (to - from);
      rates = (ds / span) * (to - from);
      accels = (d2s / (span * span)) * (to - from);
      out.elbow_n_m = a.elbow_n_m + s * (b.elbow_n_m - a.elbow_n_m);
      out.elbow_accel_n_m_s2 = (d2s / (span * span)) * (b.elbow_n_m - a.elbow_n_m);
    }
  }
  out.yaw_rad = angles.x();
  out.pitch_rad = angles.y();
  out.roll_rad = angles.z();
  const Quat qz = rot_z(angles.x()), qy = rot_y(angles.y()), qx = rot_x(angles.z());
  out.q_nb = (script.q_nb0 * qz * qy * qx).normalized();
  // Rate and acceleration of the z-y-x sequence in the frame of q_NB0: each angle's rate about its
  // axis as turned by the rotations before it, ω = ψ' e_z + Rz θ' e_y + Rz Ry ρ' e_x; its
  // derivative adds the turning of those axes (d(R v)/dt = ω_before × R v).
  const Vec3 wz(0, 0, rates.x()), wy = qz * Vec3(0, rates.y(), 0),
                                  wx = (qz * qy) * Vec3(rates.z(), 0, 0);
  const Vec3 omega0 = wz + wy + wx;
  const Vec3 alpha0 = Vec3(0, 0, accels.x()) + qz * Vec3(0, accels.y(), 0) + wz.cross(wy) +
                      (qz * qy) * Vec3(accels.z(), 0, 0) + (wz + wy).cross(wx);
  // In B: ω_B = R_0Bᵀ ω_0, and α_B = R_0Bᵀ α_0 (the d/dt of R_0B ω_B adds ω × ω = 0).
  const Quat q_0b = qz * qy * qx;
  out.omega_b_rad_s = q_0b.conjugate() * omega0;
  out.alpha_b_rad_s2 = q_0b.conjugate() * alpha0;
  return out;
}

MotionScript demo_motion_script(double duration_s, double rest_s) {
  if (duration_s <= rest_s)
    throw std::invalid_argument("demo motion: duration must exceed the rest");
  MotionScript script;
  script.name = "demo";
  const double d = deg_to_rad(1.0);
  // (fraction of the moving time, ψ, θ, ρ) in degrees.
  const double moves[][4] = {
      {0.00, 0, 0, 0}, {0.14, 12, 0, 0}, {0.22, 12, 0, 0},  {0.36, -10, 0, 0}, {0.44, -10, -9, 0},
      {0.56, 0, 9, 0}, {0.64, 0, 0, 30}, {0.74, 0, 0, -20}, {0.86, 8, 6, 10},  {1.00, 0, 0, 0},
  };
  const double moving = duration_s - rest_s;
  for (const auto& m : moves) {
    script.keyframes.push_back({rest_s + m[0] * moving, m[1] * d, m[2] * d, m[3] * d});
  }
  return script;
}

}  // namespace forearm

namespace forearm {

MotionScript static_motion(const Quat& q_nb, double duration_s) {
  MotionScript script;
  script.name = "static";
  script.q_nb0 = q_nb.normalized();
  script.keyframes = {{0.0, 0, 0, 0}, {duration_s, 0, 0, 0}};
  return script;
}

MotionScript calibration_sequence(const CalibrationSequenceSettings& s) {
  if (s.poses < 1 || !(s.hold_s > 0) || !(s.rotation_rate_rad_s > 0)) {
    throw std::invalid_argument(
        "calibration sequence: need poses >= 1, hold_s > 0 and a positive rotation rate");
  }
  std::mt19937_64 rng(s.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  // Gravity ("up") directions in B on a Fibonacci lattice, turned at random.
  const Quat turn =
      axis_angle(Vec3(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5), 2 * kPi * unit(rng));
  std::vector<Vec3> up(s.poses);
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < s.poses; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / s.poses;
    const double r = std::sqrt(1.0 - z * z);
    up[i] = turn * Vec3(r * std::cos(golden * i), r * std::sin(golden * i), z);
  }
  std::shuffle(up.begin(), up.end(), rng);

  MotionScript script;
  script.name = "calibration";
  double t = 0.0;
  Vec3 previous(0, 0, 0);
  for (int i = 0; i < s.poses; ++i) {
    // up_B = Rx(ρ)ᵀ Ry(θ)ᵀ e_z = (−sin θ, cos θ sin ρ, cos θ cos ρ); the heading ψ is free.
    const Vec3& d = up[i];
    const Vec3 angles(kPi * (2.0 * unit(rng) - 1.0), -std::asin(std::clamp(d.x(), -1.0, 1.0)),
                      std::atan2(d.y(), d.z()));
    if (i > 0) {
      const double largest = (angles - previous).cwiseAbs().maxCoeff();
      // Minimum jerk peaks at 1.875 × the mean rate.
      t += std::max(s.min_transition_s, 1.875 * largest / s.rotation_rate_rad_s);
    }
    script.keyframes.push_back({t, angles.x(), angles.y(), angles.z()});
    t += s.hold_s;
    script.keyframes.push_back({t, angles.x(), angles.y(), angles.z()});
    previous = angles;
  }
  return script;
}

std::vector<std::pair<double, double>> static_intervals(const MotionScript& script) {
  std::vector<std::pair<double, double>> out;
  const auto& k = script.keyframes;
  for (size_t i = 0; i + 1 < k.size(); ++i) {
    if (k[i].yaw_rad == k[i + 1].yaw_rad && k[i].pitch_rad == k[i + 1].pitch_rad &&
        k[i].roll_rad == k[i + 1].roll_rad && k[i + 1].t_s > k[i].t_s) {
      out.emplace_back(k[i].t_s, k[i + 1].t_s);
    }
  }
  return out;
}

MotionScript forearm_like_motion(const ForearmLikeSettings& s) {
  std::mt19937_64 rng(s.seed);
  auto uniform = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  std::mt19937_64 translation_rng(s.seed * 0x9E3779B97F4A7C15ull + 3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  MotionScript script;
  script.name = "forearm";
  Vec3 at(0, 0, 0), elbow(0, 0, 0);
  double t = 0.0;
  script.keyframes.push_back({0.0, 0, 0, 0});
  t = s.initial_rest_s;
  script.keyframes.push_back({t, 0, 0, 0});
  while (t < s.duration_s) {
    const double movement_end =
        std::min(s.duration_s, t + uniform(s.movement_min_s, s.movement_max_s));
    bool moved = false;
    while (t < movement_end) {
      const Vec3 next(uniform(-s.yaw_range_rad, s.yaw_range_rad),
                      uniform(s.pitch_min_rad, s.pitch_max_rad),
                      uniform(-s.roll_range_rad, s.roll_range_rad));
      // Long enough that the minimum-jerk peak (1.875 × the mean rate) stays within max_rate.
      const double needed = 1.875 * (next - at).cwiseAbs().maxCoeff() / s.max_rate_rad_s;
      const double step = std::max(uniform(s.submovement_min_s, s.submovement_max_s), needed);
      // No time left for a whole submovement: rest instead. A movement makes at least one, so
      // that time always advances (rests may be zero).
      if (t + step > (moved ? movement_end : s.duration_s)) break;
      moved = true;
      at = next;
      t += step;
      const Vec3 shift(unit(translation_rng), unit(translation_rng), unit(translation_rng));
      elbow = s.translation_range_m * shift;
      script.keyframes.push_back({t, at.x(), at.y(), at.z(), elbow});
    }
    if (t >= s.duration_s || !moved) break;
    t = std::min(s.duration_s, t + uniform(s.rest_min_s, s.rest_max_s));
    script.keyframes.push_back({t, at.x(), at.y(), at.z(), elbow});
  }
  if (script.keyframes.back().t_s < s.duration_s)
    script.keyframes.push_back({s.duration_s, at.x(), at.y(), at.z(), elbow});
  return script;
}

}  // namespace forearm

#pragma once
// The in-process reference of the orientation benchmarks: one float Euler step with
// renormalisation, the way a small C AHRS library (x-io Fusion style) does it. Both
// bench_orientation_update and bench_filters time it in the same run, so their figures can be
// read as ratios on a noisy machine.

#include <array>
#include <cmath>

namespace forearm::bench {

struct QuatF {
  float w, x, y, z;
};

// q ⊗ (1, ω·dt/2), renormalised.
inline QuatF float_euler_step(const QuatF& q, const std::array<float, 3>& omega, float half_dt) {
  const float wx = omega[0] * half_dt, wy = omega[1] * half_dt, wz = omega[2] * half_dt;
  const QuatF r{q.w - q.x * wx - q.y * wy - q.z * wz, q.x + q.w * wx + q.y * wz - q.z * wy,
                q.y + q.w * wy - q.x * wz + q.z * wx, q.z + q.w * wz + q.x * wy - q.y * wx};
  const float inv = 1.0f / std::sqrt(r.w * r.w + r.x * r.x + r.y * r.y + r.z * r.z);
  return {r.w * inv, r.x * inv, r.y * inv, r.z * inv};
}

}  // namespace forearm::bench

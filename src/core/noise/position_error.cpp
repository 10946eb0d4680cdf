#include "noise/position_error.hpp"

#include "noise/noise_processes.hpp"

#include <cmath>
#include <stdexcept>

namespace forearm {

Vec3 predicted_position_error_std(const Vec3& arw, const Vec3& vrw, double g, double t) {
  const double t3 = t * t * t, t5 = t3 * t * t;
  return Vec3(std::sqrt(g * g * arw.y() * arw.y() * t5 / 20.0 + vrw.x() * vrw.x() * t3 / 3.0),
              std::sqrt(g * g * arw.x() * arw.x() * t5 / 20.0 + vrw.y() * vrw.y() * t3 / 3.0),
              std::sqrt(vrw.z() * vrw.z() * t3 / 3.0));
}

PositionErrorResult simulate_position_error(const PositionErrorSettings& s) {
  if (!(s.rate_hz > 0) || !(s.duration_s > 0) || s.runs < 2) {
    throw std::invalid_argument(
        "position error simulation: need rate > 0, duration > 0 and at least 2 runs");
  }
  const double dt = 1.0 / s.rate_hz;
  const int64_t L = std::llround(s.duration_s * s.rate_hz);
  const Vec3 sigma_g = s.arw_rad_per_sqrt_s / std::sqrt(dt);  // eq. 6.3
  const Vec3 sigma_a = s.vrw_m_s_per_sqrt_s / std::sqrt(dt);
  NoiseRng rng = make_noise_rng(s.seed);
  PositionErrorResult r;
  Vec3 sum = Vec3::Zero(), sumsq = Vec3::Zero();
  for (int run = 0; run < s.runs; ++run) {
    PositionState st;
    const bool keep = run < s.example_paths;
    std::vector<Vec3> path;
    if (keep) path.reserve(L);
    for (int64_t k = 0; k < L; ++k) {
      Vec3 w, a;
      for (int i = 0; i < 3; ++i) {
        w[i] = white_noise_step(sigma_g[i], rng);  // eq. 6.4
        a[i] = (i == 2 ? s.g : 0.0) + white_noise_step(sigma_a[i], rng);
      }
      position_step(st, w, a, dt, s.g);
      if (keep) path.push_back(st.s_m);
    }
    if (keep) r.example_paths_m.push_back(std::move(path));
    sum += st.s_m;
    sumsq += st.s_m.cwiseProduct(st.s_m);
  }
  const double n = s.runs;
  for (int i = 0; i < 3; ++i) {
    const double mean = sum[i] / n;
    r.std_end_m[i] = std::sqrt(std::max(0.0, (sumsq[i] / n - mean * mean) * n / (n - 1)));
  }
  r.two_sigma_end_m = 2.0 * r.std_end_m;
  r.predicted_std_end_m =
      predicted_position_error_std(s.arw_rad_per_sqrt_s, s.vrw_m_s_per_sqrt_s, s.g, L * dt);
  for (int64_t k = 0; k < L; ++k) r.t_s.push_back((k + 1) * dt);
  return r;
}

}  // namespace forearm

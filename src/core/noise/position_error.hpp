#pragma once
// Position error propagation from identified noise (thesis §6.2.3, eq. 6.3–6.4, Fig. 6.11): the
// strapdown double integration of orientation/position_tracking.hpp fed with white noise of the
// identified ARW and VRW, against the closed form of eq. 5.5.

#include "orientation/position_tracking.hpp"

#include <cstdint>
#include <vector>

namespace forearm {

// Position error of a static sensor from white noise alone (§6.2.3): gyro ω_k = 0 + v_gyro,
// accelerometer a_k = (0, 0, g) + v_acc (eq. 6.4), σ = RW/√dt per axis (eq. 6.3), the initial
// orientation known exactly; `runs` Monte-Carlo streams of `duration_s`.
struct PositionErrorSettings {
  Vec3 arw_rad_per_sqrt_s = Vec3::Zero();
  Vec3 vrw_m_s_per_sqrt_s = Vec3::Zero();
  double rate_hz = 100.0;
  double duration_s = 5.0;
  int runs = 500;
  int example_paths = 3;
  double g = kStandardGravity;
  uint64_t seed = 6;
};

struct PositionErrorResult {
  Vec3 std_end_m = Vec3::Zero();            // across runs, at duration_s
  Vec3 two_sigma_end_m = Vec3::Zero();      // 2σ per axis (the thesis' figure)
  Vec3 predicted_std_end_m = Vec3::Zero();  // closed form below
  std::vector<double> t_s;                  // sample times of the example paths
  std::vector<std::vector<Vec3>> example_paths_m;
};

PositionErrorResult simulate_position_error(const PositionErrorSettings& s);

// Closed form for small angles: a tilt random walk about y (x) moves gravity onto x (y),
// σ² = g²·ARW²·t⁵/20, plus the velocity random walk integrated once more, VRW²·t³/3 (eq. 5.5).
Vec3 predicted_position_error_std(const Vec3& arw, const Vec3& vrw, double g, double t_s);

}  // namespace forearm

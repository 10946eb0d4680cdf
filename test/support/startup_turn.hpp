#pragma once
// A slow turn about the vertical added to a simulated record (test_gyro_bias_estimator and
// bench_bias): the rate ω along gravity in the sensor frame during [from_s, to_s). Such a turn
// changes neither the rate variance nor gravity in the sensor frame, so to the stillness bias
// estimator it looks exactly like bias. On a still record it is exactly a constant-rate turn;
// before a motion it only turns the whole later trajectory about the vertical, which changes no
// later relative orientation, so the truth of q(ta)⁻¹ q(tb) after the turn stays as recorded.

#include "support/orientation_sim_data.hpp"

#include <cmath>

namespace forearm::test {

inline void add_vertical_turn(SimRecord& r, double rate_rad_s, double from_s, double to_s) {
  for (size_t k = 0; k < r.samples.size(); ++k) {
    const double t = double(k) / r.rate_hz;
    if (t < from_s - 1e-9 || t >= to_s - 1e-9) continue;
    r.samples[k].gyro_rad_s += rate_rad_s * (r.truth[k].q_ns.conjugate() * Vec3::UnitZ());
  }
}

}  // namespace forearm::test

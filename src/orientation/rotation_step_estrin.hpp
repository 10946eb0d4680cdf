#pragma once
// The step quaternion exp(½ (0, ω) dt) of eq. 3.12, as rotation_step in orientation_integration.hpp
// (same series to a⁸ for a = |ω| dt/2 < 0.25 rad, cos/sin beyond), evaluated for the aided
// filters' dependency chains: Estrin's scheme instead of Horner's (three levels of the series
// instead of six) and reciprocal constants instead of divisions, which would queue on the one
// divider with the filters' own square roots and divisions. Equal to rotation_step up to rounding.

#include "common/quaternion.hpp"

#include <cmath>

namespace forearm {

inline Quat rotation_step_estrin(double wx, double wy, double wz, double dt) {
  const double h = 0.5 * dt;
  const double x = wx * h, y = wy * h, z = wz * h;  // axis · a
  const double a2 = (x * x + y * y) + z * z;
  double c, s_over_a;
  if (a2 < 0.0625) {
    const double a4 = a2 * a2, a8 = a4 * a4;
    c = ((1.0 - 0.5 * a2) + a4 * (1.0 / 24 - a2 * (1.0 / 720))) +
        a8 * (1.0 / 40320 - a2 * (1.0 / 3628800));
    s_over_a = ((1.0 - a2 * (1.0 / 6)) + a4 * (1.0 / 120 - a2 * (1.0 / 5040))) +
               a8 * (1.0 / 362880 - a2 * (1.0 / 39916800));
  } else {
    const double a = std::sqrt(a2);
    c = std::cos(a);
    s_over_a = std::sin(a) / a;
  }
  return Quat(c, x * s_over_a, y * s_over_a, z * s_over_a);
}

}  // namespace forearm

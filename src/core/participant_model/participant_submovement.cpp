#include "participant_model/participant_submovement.hpp"

#include "tac/tac_metrics.hpp"

#include <algorithm>
#include <cmath>

namespace forearm {

MinimumJerkSample minimum_jerk(double tau) {
  const double x = std::clamp(tau, 0.0, 1.0);
  const double x2 = x * x, x3 = x2 * x;
  return {x3 * (10.0 - 15.0 * x + 6.0 * x2), 30.0 * x2 * (1.0 - 2.0 * x + x2)};
}

double fitts_movement_time_s(const FittsLaw& law, double distance, double width) {
  // The same ID as the metrics' nominal throughput, so model and analysis agree on "bits".
  return law.a_s + law.b_s_per_bit * index_of_difficulty_bits(distance, width);
}

Vec2 submovement_position(const Submovement& m, double t) {
  return m.from + minimum_jerk((t - m.t_start_s) / m.duration_s).s * (m.to - m.from);
}

Vec2 submovement_velocity(const Submovement& m, double t) {
  const double tau = (t - m.t_start_s) / m.duration_s;
  if (tau <= 0.0 || tau >= 1.0) return Vec2::Zero();
  return minimum_jerk(tau).ds_dtau / m.duration_s * (m.to - m.from);
}

bool submovement_done(const Submovement& m, double t) { return t >= m.t_start_s + m.duration_s; }

Vec2 noisy_displacement(const Vec2& planned, double sd_along, double sd_across, double n_along,
                        double n_across) {
  const double d = planned.norm();
  if (!(d > 0.0)) return Vec2::Zero();
  const Vec2 along = planned / d;
  const Vec2 across(-along.y(), along.x());
  return planned + d * (sd_along * n_along * along + sd_across * n_across * across);
}

}  // namespace forearm

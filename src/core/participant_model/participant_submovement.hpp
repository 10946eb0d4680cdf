#pragma once
// One aimed submovement of the simulated participant: a straight minimum-jerk movement in
// set-point space from where the person's hand is to where it lands, with a Fitts'-law duration
// and signal-dependent end-point noise.
//
//  - Minimum jerk (Flash & Hogan 1985): s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ for τ = t/T in [0, 1]; the
//    position is from + s(τ)·(to − from), the speed peaks at τ = 1/2 with 1.875·D/T.
//  - Duration (Fitts 1954, Shannon form of MacKenzie 1992): T = a + b·log2(D/W + 1), D the
//    amplitude, W the target width (2·radius); a and b belong to the device (participant_settings).
//  - End point (Harris & Wolpert 1998; Schmidt et al. 1979): noise grows with the motor command,
//    so its SD is a fraction of the amplitude, along the movement and across it separately
//    (along is larger for aimed movements). The optimised-submovement model (Meyer et al. 1988)
//    then follows from the closed loop: a primary submovement that lands outside is followed by
//    a corrective one (participant_model.hpp).

#include "common/quaternion.hpp"

namespace forearm {

inline constexpr double kMinimumJerkPeakSpeedFactor = 1.875;  // max ds/dτ

struct MinimumJerkSample {
  double s = 0;        // normalised position, 0 → 1
  double ds_dtau = 0;  // normalised speed
};
// τ is clamped into [0, 1]: before the start the movement has not begun, after it has ended.
MinimumJerkSample minimum_jerk(double tau);

struct FittsLaw {
  double a_s = 0;          // intercept
  double b_s_per_bit = 0;  // slope
};
// a + b·log2(D/W + 1); D ≥ 0, W > 0.
double fitts_movement_time_s(const FittsLaw& law, double distance, double width);

struct Submovement {
  double t_start_s = 0;
  double duration_s = 1;
  Vec2 from = Vec2::Zero();
  Vec2 to = Vec2::Zero();
};
Vec2 submovement_position(const Submovement& m, double t_s);
Vec2 submovement_velocity(const Submovement& m, double t_s);  // per second
bool submovement_done(const Submovement& m, double t_s);

// The displacement a person produces when aiming at `planned`: planned + n_along·sd_along·|planned|
// along it + n_across·sd_across·|planned| across it, with n_along, n_across standard normal
// draws supplied by the caller (so the function stays pure). Zero stays zero.
Vec2 noisy_displacement(const Vec2& planned, double sd_along_fraction, double sd_across_fraction,
                        double n_along, double n_across);

}  // namespace forearm

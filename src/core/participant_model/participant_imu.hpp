#pragma once
// How the simulated participant turns an intended set-point change into forearm motion for IMU
// control (thesis §5.3, eq. 5.17–5.21), and the forearm's physiological tremor.
//
//  - Internal model: the person has learned the gain k and moves the forearm linearly,
//    yaw ψ = Δφ1 / k (about the forearm's z, moves φ1) and pitch θ = −Δφ2 / k (about its y; the
//    control law gives φ2 = −k·sin θ for q = Rz(ψ)·Ry(θ)). The control law itself is
//    k·sin(·), so a large intended change lands slightly short (72° intended gives 71.2° at
//    k = 5): a small, systematic error that visual feedback corrects, like the real nonlinearity.
//  - Tremor: physiological tremor of the outstretched arm is a narrow band around 8–12 Hz with
//    a small amplitude, tens of µm at the hand (Elble & Koller 1990, "Tremor"), i.e. a few
//    hundredths of a degree of forearm rotation; modelled as three sinusoids per
//    axis with frequencies and phases drawn once per block, scaled to the configured RMS. Through
//    the gain k it is k times larger on the cursor, which is why it matters for small targets.

#include "common/quaternion.hpp"

#include <random>

namespace forearm {

struct ParticipantTremorSettings {
  double rms_rad = deg_to_rad(0.02);  // per forearm axis
  double freq_min_hz = 8.0;
  double freq_max_hz = 12.0;
};

struct ForearmAngles {
  double yaw_rad = 0;    // ψ about the forearm's z (moves φ1)
  double pitch_rad = 0;  // θ about the forearm's y (moves φ2)
};

// The person's linear inverse of eq. 5.21 for a set-point change relative to activation.
ForearmAngles forearm_angles_for_intent(const Vec2& delta_phi_rad, double gain);
// q = Rz(ψ)·Ry(θ): the forearm's rotation since activation (q_B_a B), for the IMU simulator.
Quat forearm_rotation(const ForearmAngles& angles);

inline constexpr int kTremorComponents = 3;
struct TremorState {
  double freq_hz[2][kTremorComponents] = {};
  double phase_rad[2][kTremorComponents] = {};
};
TremorState tremor_begin(const ParticipantTremorSettings& settings, std::mt19937_64& rng);
// The tremor's (yaw, pitch) at time t; a pure function of t once drawn.
ForearmAngles tremor_at(const ParticipantTremorSettings& settings, const TremorState& state,
                        double t_s);
// The RMS of the tremor's angular rate, both axes together (what a gyro sees of it): each
// sinusoid A·sin(ωt) contributes (A·ω)²/2. 1.4-2.1 deg/s for the default 0.02 deg at 8-12 Hz,
// under the guided alignment's stillness limit of 3 deg/s.
double tremor_rate_rms(const ParticipantTremorSettings& settings, const TremorState& state);

// The guided sensor-to-forearm alignment (alignment_procedure.hpp; thesis §5.3.2, Fig. 5.6) as
// the person does it, in the simulator's forearm angles (forearm_motion.hpp: q_NB = Rz(ψ)·Ry(θ),
// zero angles being the forearm horizontal, pointing forward, elbow-flexion axis B y horizontal,
// B z up; the participant's neutral):
//  - step 0, "vertical, hand down": θ = +90°, ψ = 0. Ry(90°) turns B x onto −N z, so at rest the
//    sensor reads g along −x and align_forearm's S e_x = −ā_v/|ā_v| is the forearm's x (5.15);
//  - step 1, "horizontal": θ = 0, ψ = 0: B z is up, so S e_z = +ā_h/|ā_h| is the forearm's z.
// With the sensor carried unturned (q_SB = I) an accepted alignment is then the identity.
// Any other step (done) is the neutral pose, which is also the horizontal one.
ForearmAngles alignment_pose(int step_done);

// A point-to-point forearm movement with a minimum-jerk profile (rate and acceleration zero at
// both ends, as in the simulator's keyframes); `from` before the start, `to` after the end.
struct ForearmMove {
  ForearmAngles from, to;
  double start_s = 0.0;
  double duration_s = 1.0;
};
ForearmAngles forearm_move_at(const ForearmMove& move, double t_s);

}  // namespace forearm

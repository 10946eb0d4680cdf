#pragma once
// The simulated participant of the TAC tests (thesis §3.7, §5.5): what a person intends, and when,
// given what they see. One step per sample; plain state, no hidden globals, a seeded generator in
// the state, so a seed gives the same person on every platform.
//
// What the person does with each target (times in s of the caller's clock):
//   idle ──target shown──▶ reacting (reaction time) ──▶ [IMU: click, click_to_move] ──▶ plan
//   plan: aim at the target centre from the cursor as seen; a simultaneous movement (one
//         straight submovement), or a sequential one (rotation φ1, then flexion φ2). Four-channel
//         control is always sequential (§3.2): drive rotation, relax, switch burst, drive flexion.
//   moving: minimum-jerk submovements (participant_submovement.hpp), duration from Fitts' law
//         with the device's a, b (for four-channel control at least what v_max allows), the end
//         point with signal-dependent noise. Each joint's displacement is taken from the cursor
//         as seen when that joint's segment starts, so errors of velocity control are corrected.
//   verifying (verification_s) ──inside──▶ holding ──leaves──▶ verifying
//                              ──outside──▶ plan again: a corrective submovement (Meyer et al.
//                                           1988), its duration again from Fitts' law.
//   The trial ending (target no longer shown) returns the person to idle.
//   IMU control switched off during the attempt by something else than the person (a watchdog):
//   after kNoticeControlLostS without control they click again, and again while it stays off.
//
// Output: the intended set-point φ and its velocity (rad, rad/s) in set-point space, a click
// flag, and what the muscles do for four-channel control (participant_emg.hpp turns that into
// U1, U2). Per device the caller turns this into input (see participant_study.hpp for the
// in-process plants, and the nodes for the real pipeline):
//   mouse: the cursor follows φ (relative to the trial's home).
//   imu:   φ − φ(at the click) through the person's internal model gives forearm angles
//          (participant_imu.hpp), plus tremor, for the IMU simulator; the tracker's control law
//          turns them back into a set-point.
//   emg4:  emg_envelopes(settings.emg, control, output.emg) → four_channel_step.
// The person only ever uses the seen set-point (view) to decide; the intent is their hand.

#include "participant_model/participant_settings.hpp"
#include "tac/tac_metrics.hpp"

#include <cstdint>
#include <random>
#include <vector>

namespace forearm {

// The block the person is in (constant for a block of trials).
struct ParticipantBlock {
  TacDevice device = TacDevice::kImu;
  TacTask task = TacTask::kCursor;
  double day = 1.0;                       // training day, for the learning law (≥ 1)
  double v_max_rad_s = deg_to_rad(90.0);  // four-channel control's v_max the person is adjusted to
};

// What the person sees (TASK_STATE and the screen).
struct ParticipantView {
  bool target_shown = false;         // a trial is waiting or running
  int64_t target_key = 0;            // changes with every new target (e.g. its shown utime)
  TargetCircle target;               // rad
  Vec2 setpoint_rad = Vec2::Zero();  // the cursor / the hand as shown
  bool control_active = false;       // IMU: the control mode is on
};

enum class ParticipantPhase { kIdle, kReacting, kClicking, kMoving, kVerifying, kHolding };
const char* to_string(ParticipantPhase phase);

enum class PlanStepKind { kMove, kPause, kRelax, kSwitchBurst };
enum class PlanAxis { kBoth, kRotation, kFlexion };
struct PlanStep {
  PlanStepKind kind = PlanStepKind::kMove;
  PlanAxis axis = PlanAxis::kBoth;
  double duration_s = 0;  // pause, relax, burst; a move's duration is set when it starts
};

// How long a person moves with the cursor no longer following before clicking again (about two
// reaction times: the missing motion is noticed, then the button pressed). Long enough that an
// activation on its way over the bus is not clicked twice.
inline constexpr double kNoticeControlLostS = 0.5;

struct ParticipantState {
  ParticipantBlock block;
  EffectiveMotor motor;  // settings on the block's day
  std::mt19937_64 rng;
  ParticipantPhase phase = ParticipantPhase::kIdle;
  bool have_target = false;
  int64_t target_key = 0;
  double phase_end_s = 0;      // reacting, clicking, verifying; and the current step's end
  double control_lost_s = -1;  // IMU: since when control is off during the attempt (< 0: it is on)
  bool sequential = false;     // this trial's strategy
  Vec2 intent = Vec2::Zero();  // the hand, in set-point space
  std::vector<PlanStep> plan;
  size_t plan_index = 0;
  double step_start_s = 0;
  Submovement movement;                      // of the current move step
  int direction = 1;                         // of the current four-channel step
  int submovements = 0;                      // in this trial: primary + corrective
  int plans = 0;                             // in this trial: 1 + corrections
  std::vector<double> movement_durations_s;  // this trial's submovements, for analysis
  std::vector<double> movement_amplitudes;   // the planned (noise-free) amplitudes
};

struct ParticipantOutput {
  Vec2 intent_rad = Vec2::Zero();
  Vec2 intent_velocity_rad_s = Vec2::Zero();
  bool click = false;  // press the button now (IMU activation / attempt start)
  ParticipantPhase phase = ParticipantPhase::kIdle;
  EmgCommand emg;  // four-channel control
};

// Throws std::invalid_argument for bad settings (validate) or day < 1.
ParticipantState participant_begin(const ParticipantSettings& settings,
                                   const ParticipantBlock& block, uint64_t seed,
                                   const Vec2& intent0 = Vec2::Zero());

ParticipantOutput participant_step(const ParticipantSettings& settings, ParticipantState& state,
                                   const ParticipantView& view, double t_s);

}  // namespace forearm

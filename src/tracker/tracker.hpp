#pragma once
// The tracker's logic as plain code: orientation integration, the control law with activation,
// and the safety hold. The node (tracker_node) feeds it samples, commands and the time, and
// publishes what it returns; nothing here touches the bus or a clock.
//
// Safety (docs/design.md): set-points never leave the joint limits; a non-finite sample is
// rejected; when the samples of the input that drives the control stop for longer than its
// limit (IMU: stale_after_s, sEMG: emg_stale_after_s) the set-point holds and control
// deactivates, and the status says why. A watchdog acts only on its own scheme: a stalled IMU
// does not switch the four-channel control off (its set-points come from the sEMG), and
// activation is refused only while the driving input is stale.
//
// The clutch rule (§5.5: "one activation per attempt"): while a trial runs, the participant's
// own switch (a click, a co-contraction) can switch control on but neither off nor re-reference
// it; such a request is ignored and counted, and the reason says so. The task runner and the
// conductor still switch control off at any time. ClutchRule::kFree lets the participant toggle
// during a trial, for protocols that allow it.
//
// Calibration (thesis §5.1, eq. 3.2-3.5): with a calibration in effect every raw sample is
// corrected before the orientation filter, the bias estimator and the alignment see it; the
// gyro's temperature model goes to the bias estimator (imu_calibration.hpp,
// apply_calibration_except_gyro_temperature). The guided capture (calibration_capture.hpp) records
// raw samples, solves, and puts its result in effect from the next sample on.
//
// The four-channel adjustment (§6.3.1, four_channel_adjustment.hpp) runs on the sEMG samples:
// control goes off while it runs and while its proposal awaits the conductor; accepting puts the
// (possibly changed) thresholds in effect for the four-channel control.
//
// The tracker's mode is four small states; TrackerState, what the status shows, is made of them:
//
//   procedure   none ──start(p)──▶ p ──its result (accepted, solved, refused)──▶ none
//                                  │    sEMG adjustment: proposed ──accept──▶ none
//                                  └──cancel(p)──▶ none;  start(q) cancels p first: one at a time
//   control     off ──activate (no procedure runs, the driving input is fresh)──▶ on
//               on ──deactivate, its watchdog, a bad sample of its input, a start(p)──▶ off
//   watchdog    waiting ──usable sample──▶ fresh ──silent past its limit, or a bad sample──▶ frozen
//   (per input) frozen ──usable sample──▶ fresh;  a bad sample freezes from waiting too
//   trial       none ⇄ running under a clutch rule (one activation per attempt, or free)
//
// Every change of state comes with a reason: a code for programs (TrackerReason) and a sentence
// for people that names the details (which sample, how long, which procedure).

#include "common/imu_sample.hpp"
#include "orientation/orientation_control.hpp"
#include "orientation/orientation_estimator.hpp"
#include "orientation/orientation_integration.hpp"
#include "orientation/alignment_procedure.hpp"
#include "calibration/calibration_capture.hpp"
#include "calibration/imu_calibration.hpp"
#include "orientation/cocontraction.hpp"
#include "orientation/four_channel_adjustment.hpp"
#include "orientation/four_channel_control.hpp"
#include "orientation/joint_dynamics.hpp"
#include "common/sequence_monitor.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <utility>

namespace forearm {

// Which control law drives the set-points while control is active.
enum class ControlScheme {
  kImuOrientation,  // the orientation-based 2-DoF control (§5.3, eq. 5.17-5.21)
  kFourChannelEmg,  // the clinical reference: four-channel sEMG velocity control (§3.2)
};

// What the participant's own switch asks for.
enum class ParticipantSwitch { kOn, kOff, kToggle };

struct TrackerSettings {
  ControlScheme scheme = ControlScheme::kImuOrientation;
  FourChannelSettings four_channel;
  bool emg_cocontraction_activation = false;  // a co-contraction toggles the IMU control
  CoContractionSettings cocontraction;
  JointDynamicsSettings prosthesis;  // instantaneous by default, as in the thesis
  AlignmentProcedureSettings alignment;
  CalibrationCaptureSettings calibration_capture;
  FourChannelAdjustmentSettings emg_adjustment;
  std::optional<ImuCalibration> calibration;  // in effect from the first sample; none: raw
  std::string calibration_id;                 // its name for TRACKER_STATUS ("" with none)
  Filter filter = Filter::kEuler;             // the thesis' choice (§5.3.2)
  OrientationEstimatorSettings estimation;    // gyro bias estimator and the aided filters' settings
  OrientationControlSettings control;
  Quat q_sb = Quat::Identity();    // sensor-to-forearm alignment A_SB
  double stale_after_s = 0.05;     // no IMU sample for this long: freeze
  double emg_stale_after_s = 0.1;  // no sEMG sample for this long (four-channel control): hold
  double max_step_s = 0.1;         // a device-time step longer than this is a break
  // Readings no forearm makes and no wearable IMU can report (BMX055-class ranges are ±2000 °/s
  // and ±16 g): a glitch or a corrupt frame, rejected like a non-finite one.
  double max_rate_rad_s = 2500.0 * kRadPerDeg;
  double max_accel_m_s2 = 20.0 * kStandardGravity;
};

// Why the last change of state happened (TRACKER_STATUS.reason_code, its REASON_* constants).
enum class TrackerReason {
  kWaitingForImu,
  kTracking,  // the first IMU sample
  kActivated,
  kDeactivated,
  kActivationRefusedProcedure,  // a guided procedure runs
  kActivationRefusedInput,      // the input that drives the control is stale, bad or not there yet
  kSwitchIgnored,               // the participant's switch, under the clutch rule
  kImuRejected,                 // a non-finite or implausible sample
  kImuTimeJump,                 // a device-time step that cannot be integrated
  kImuStale,
  kImuResumed,
  kEmgRejected,
  kEmgStale,
  kEmgResumed,
  kAlignmentStarted,
  kAlignmentProgress,
  kAlignmentAccepted,
  kAlignmentRefused,
  kAlignmentCancelled,
  kCalibrationStarted,
  kCalibrationProgress,
  kCalibrationSolved,
  kCalibrationRefused,
  kCalibrationCancelled,
  kEmgAdjustmentStarted,
  kEmgAdjustmentProgress,
  kEmgAdjustmentProposed,
  kEmgAdjustmentRefused,
  kEmgAdjustmentCancelled,
  kEmgAdjustmentAccepted,
  kEmgAdjustmentNotAccepted,  // the conductor's settings are invalid; the proposal still waits
  kEmgAdjustmentNoProposal,   // an accept with nothing to accept
};

enum class TrackerState {
  kWaitingForImu,
  kTracking,
  kActive,
  kFrozen,
  kAligning,
  kCalibrating,
  kAdjustingEmg
};

struct TrackerOutput {
  Quat q_ns = Quat::Identity();
  Vec2 phi_rad = Vec2::Zero();
  bool active = false;
  bool frozen = false;
  bool integrated = false;  // false when the sample was rejected or started a new time base
};

class Tracker {
 public:
  explicit Tracker(TrackerSettings settings);

  // One IMU sample with its bus sequence number, received at host time now_s.
  TrackerOutput on_imu(const ImuSample& sample, int64_t seq, double now_s);

  // One sample of the two electrodes' envelopes (V) at device time t_s, received at host time
  // now_s: drives the four-channel control, or detects a co-contraction that toggles the IMU
  // control. The output's `activation_changed` says whether it did. NaN in a channel means "not
  // measured" (that channel moves nothing); an infinite envelope is a bad sample: rejected, and
  // under the four-channel control the set-point holds and control goes off.
  struct EmgOutput {
    Vec2 phi_rad = Vec2::Zero();
    bool active = false;
    bool activation_changed = false;
    int joint = 0;  // four-channel control: the joint it drives now
    double velocity_rad_s = 0.0;
  };
  // `saturated`: the source flagged the sample (emg_sample_t FLAG_SATURATED), for the adjustment.
  EmgOutput on_emg(double t_s, double u1_v, double u2_v, double now_s, bool saturated = false);
  // A sample the node could not use (e.g. a channel NaN without FLAG_CHANNEL_MISSING): counted,
  // and under the four-channel control the set-point holds and control goes off, with `why`.
  void reject_emg(const std::string& why);

  void set_scheme(ControlScheme scheme);

  // The guided procedures, one at a time: the alignment (§5.3.2: the next two held poses give
  // A_SB; an accepted one replaces q_sb), the calibration capture (§5.1: held poses are
  // collected until the set is solvable, then the result is in effect, calibration(); a refused
  // or cancelled capture leaves the calibration before it in effect) and the four-channel
  // adjustment (see the top). Starting one switches control off and cancels the one running;
  // while one runs, activation is refused.
  enum class Procedure { kNone, kAlignment, kCalibration, kEmgAdjustment };
  void start(Procedure procedure);
  // Nothing unless `procedure` is the one running.
  void cancel(Procedure procedure, const std::string& why);
  // The one running; the sEMG adjustment also while its proposal awaits accept.
  Procedure procedure() const { return procedure_; }
  // The procedure whose result came since the last call (the alignment accepted or refused, the
  // calibration solved or refused, the sEMG adjustment proposed or refused), once; else kNone.
  Procedure take_finished() { return std::exchange(finished_, Procedure::kNone); }
  const AlignmentProcedureState& alignment_progress() const { return alignment_; }
  const AlignmentResult& alignment_result() const { return alignment_.result; }
  const CalibrationCaptureState& calibration_progress() const { return capture_; }
  const FourChannelAdjustmentState& emg_adjustment_progress() const { return adjustment_; }
  // The sEMG adjustment's proposal (or the reason it was refused) is in
  // emg_adjustment_progress().result once it finished. accept_emg_adjustment() puts `settings`
  // (the proposal, or the conductor's changes of it) in effect; false with reason() when there is
  // no proposal or the settings are invalid (validate_adjustment). accept_emg_adjustment_changes()
  // does the same from EMG_ADJUST_ACCEPT's argument (apply_adjustment_changes: "" or a JSON object
  // of changes); a refusal keeps the settings in effect and the proposal waiting.
  bool accept_emg_adjustment(const FourChannelSettings& settings);
  bool accept_emg_adjustment_changes(const std::string& changes, const std::string& who);

  // Puts a calibration in effect (or none); the gyro bias estimate starts again, since its units
  // change. id names it in the status.
  void set_calibration(std::optional<ImuCalibration> calibration, const std::string& id);
  const std::optional<ImuCalibration>& calibration() const { return settings_.calibration; }
  const std::string& calibration_id() const { return settings_.calibration_id; }

  // The control mode (§5.3.1): off, or on from the reference of its activation.
  enum class Control { kOff, kOn };
  // Control mode on: stores q(t_a) and φ0 = the set-point held now (eq. 5.17, 5.21).
  void activate(const std::string& why);
  void deactivate(const std::string& why);
  // The participant's own switch, under the clutch rule of the running trial (see the top).
  // Returns false when the rule ignored it.
  bool participant_switch(ParticipantSwitch request, const std::string& who);
  // The clutch rule in force: none between trials, else the running trial's.
  enum class Clutch { kNoTrial, kOneActivationPerTrial, kFree };
  // Whether a trial runs now (the task's TASK_STATE), and the rule it runs under.
  void set_trial_running(bool running, ClutchRule rule = ClutchRule::kOneActivationPerTrial);
  bool trial_running() const { return clutch_ != Clutch::kNoTrial; }
  Clutch clutch() const { return clutch_; }
  int64_t ignored_switches() const { return ignored_switches_; }
  void set_rotation_only(bool rotation_only);
  // Moves the set-point to phi_rad (clamped to the joint limits), e.g. to a prosthesis trial's
  // start configuration; a running activation continues from there (φ0 = phi_rad, q(t_a) now).
  void set_setpoint(const Vec2& phi_rad);
  void reset_setpoint() { set_setpoint(Vec2::Zero()); }

  // Call regularly with the host time; freezes when the IMU samples, or under the four-channel
  // control the sEMG samples, have gone stale. Returns true when this call froze the output.
  bool check_stale(double now_s);
  // What each input's watchdog sees (see the top). The sEMG's freezes only under the
  // four-channel control: a co-contraction detector without samples simply sees nothing.
  enum class Watch { kWaiting, kFresh, kFrozen };
  Watch imu_watch() const { return imu_; }
  Watch emg_watch() const { return emg_; }
  // "" for a plausible sample, else why not ("implausible (|gyro| … > …)").
  std::string implausibility(const ImuSample& sample) const;

  TrackerState state() const;
  bool control_active() const { return control_ == Control::kOn; }
  TrackerReason reason_code() const { return reason_code_; }
  const std::string& reason() const { return reason_; }  // the reason for people
  const SequenceStats& sequence() const { return sequence_; }
  int64_t rejected() const { return rejected_; }
  int64_t emg_rejected() const { return emg_rejected_; }
  double rate_hz() const { return rate_hz_; }
  double sample_age_s(double now_s) const;
  const Quat& orientation() const { return q_ns_; }
  const OrientationEstimatorState& estimation() const { return estimator_; }  // bias, stillness
  const Vec2& setpoint() const { return phi_; }
  const TrackerSettings& settings() const { return settings_; }

 private:
  TrackerSettings settings_;
  Quat q_ns_ = Quat::Identity();  // q(t0) = identity: the start orientation is irrelevant (§5.3.2)
  OrientationEstimatorState estimator_;
  Control control_ = Control::kOff;
  Activation activation_;
  Vec2 phi_ = Vec2::Zero();      // the prosthesis' joints (after the dynamics model)
  Vec2 command_ = Vec2::Zero();  // what the control law asks for
  JointDynamicsState joints_;
  FourChannelState four_channel_;
  CoContractionState cocontraction_;
  Clutch clutch_ = Clutch::kNoTrial;
  int64_t ignored_switches_ = 0;
  bool emg_drives() const { return settings_.scheme == ControlScheme::kFourChannelEmg; }
  // Whether the input the current scheme is driven by is fresh (the other may be stale).
  bool driving_input_fresh() const;

  Watch imu_ = Watch::kWaiting;
  // Of the last usable IMU sample; none before the first (a rejected one is not a time base).
  std::optional<int64_t> last_device_time_us_;
  double last_sample_host_s_ = 0.0;
  double rate_hz_ = 0.0;
  int64_t rejected_ = 0;
  SequenceStats sequence_;
  Watch emg_ = Watch::kWaiting;
  double last_emg_t_s_ = NAN;
  double last_emg_host_s_ = 0.0;
  int64_t emg_rejected_ = 0;

  Procedure procedure_ = Procedure::kNone;
  Procedure finished_ = Procedure::kNone;  // see take_finished()
  // The end of the running procedure's recording with its result: take_finished() reports it,
  // and control may come back unless the result awaits the conductor (the sEMG proposal).
  void finish(TrackerReason code, std::string reason, bool awaits_accept = false);
  AlignmentProcedureState alignment_;
  void step_alignment(const ImuSample& sample, double dt);
  CalibrationCaptureState capture_;
  void step_calibration(const ImuSample& raw);
  FourChannelAdjustmentState adjustment_;
  void step_emg_adjustment(double t_s, double u1, double u2, bool saturated);

  double last_dynamics_t_s_ = NAN;
  void apply_command(double t_s);
  void say(TrackerReason code, std::string reason);
  TrackerReason reason_code_ = TrackerReason::kWaitingForImu;
  std::string reason_ = "waiting for IMU samples";
};

}  // namespace forearm

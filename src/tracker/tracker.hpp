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
  std::optional<ImuCalibration> calibration;   // in effect from the first sample; none: raw
  std::string calibration_id;                  // its name for TRACKER_STATUS ("" with none)
  Integrator integrator = Integrator::kEuler;  // the thesis' choice (§5.3.2)
  OrientationEstimatorSettings estimation;  // gyro bias estimator and the aided filters' settings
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

  // The guided alignment (§5.3.2): control goes off; the next two held poses give A_SB. The
  // result of the last one is in alignment_result(); an accepted one replaces q_sb.
  void start_alignment();
  void cancel_alignment(const std::string& why);
  bool aligning() const { return aligning_; }
  const AlignmentProcedureState& alignment_progress() const { return alignment_; }
  // True once after an alignment finished (accepted or refused); clears the flag.
  bool take_alignment_finished() {
    const bool f = alignment_finished_;
    alignment_finished_ = false;
    return f;
  }
  const AlignmentResult& alignment_result() const { return alignment_.result; }

  // The guided calibration capture (§5.1): control goes off; held poses are collected until the
  // set is solvable, then the result is in effect (calibration()) and
  // take_calibration_finished() says so once. A refused or cancelled capture leaves the
  // calibration in effect before it unchanged. Not while aligning, and vice versa.
  void start_calibration();
  void cancel_calibration(const std::string& why);
  bool calibrating() const { return calibrating_; }
  const CalibrationCaptureState& calibration_progress() const { return capture_; }
  bool take_calibration_finished() {
    const bool f = calibration_finished_;
    calibration_finished_ = false;
    return f;
  }
  // The four-channel adjustment (see the top): started, it records the sEMG; its proposal (or the
  // reason it was refused) is in emg_adjustment_progress().result once
  // take_emg_adjustment_finished() says so. accept_emg_adjustment() puts `settings` (the proposal,
  // or the conductor's changes of it) in effect; false with reason() when there is no proposal or
  // the settings are invalid (validate_adjustment). accept_emg_adjustment_changes() does the same
  // from EMG_ADJUST_ACCEPT's argument (apply_adjustment_changes: "" or a JSON object of changes);
  // a refusal keeps the settings in effect and the proposal waiting. A proposal not yet accepted
  // keeps control off.
  void start_emg_adjustment();
  void cancel_emg_adjustment(const std::string& why);
  bool accept_emg_adjustment(const FourChannelSettings& settings);
  bool accept_emg_adjustment_changes(const std::string& changes, const std::string& who);
  bool adjusting_emg() const { return adjusting_emg_; }
  const FourChannelAdjustmentState& emg_adjustment_progress() const { return adjustment_; }
  bool take_emg_adjustment_finished() {
    const bool f = adjustment_finished_;
    adjustment_finished_ = false;
    return f;
  }

  // Puts a calibration in effect (or none); the gyro bias estimate starts again, since its units
  // change. id names it in the status.
  void set_calibration(std::optional<ImuCalibration> calibration, const std::string& id);
  const std::optional<ImuCalibration>& calibration() const { return settings_.calibration; }
  const std::string& calibration_id() const { return settings_.calibration_id; }

  // Control mode on: stores q(t_a) and φ0 = the set-point held now (eq. 5.17, 5.21).
  void activate(const std::string& why);
  void deactivate(const std::string& why);
  // The participant's own switch, under the clutch rule of the running trial (see the top).
  // Returns false when the rule ignored it.
  bool participant_switch(ParticipantSwitch request, const std::string& who);
  // Whether a trial runs now (the task's TASK_STATE), and the rule it runs under.
  void set_trial_running(bool running, ClutchRule rule = ClutchRule::kOneActivationPerTrial);
  bool trial_running() const { return trial_running_; }
  int64_t ignored_switches() const { return ignored_switches_; }
  void set_rotation_only(bool rotation_only);
  // Moves the set-point to phi_rad (clamped to the joint limits), e.g. to a prosthesis trial's
  // start configuration; a running activation continues from there (φ0 = phi_rad, q(t_a) now).
  void set_setpoint(const Vec2& phi_rad);
  void reset_setpoint() { set_setpoint(Vec2::Zero()); }

  // Call regularly with the host time; freezes when the IMU samples, or under the four-channel
  // control the sEMG samples, have gone stale. Returns true when this call froze the output.
  bool check_stale(double now_s);
  // "" for a plausible sample, else why not ("implausible (|gyro| … > …)").
  std::string implausibility(const ImuSample& sample) const;

  TrackerState state() const;
  bool control_active() const { return active_; }
  const std::string& reason() const { return reason_; }
  const SequenceStats& sequence() const { return sequence_; }
  int64_t rejected() const { return rejected_; }
  int64_t emg_rejected() const { return emg_rejected_; }
  bool emg_stale() const { return emg_frozen_; }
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
  Activation activation_;
  Vec2 phi_ = Vec2::Zero();      // the prosthesis' joints (after the dynamics model)
  Vec2 command_ = Vec2::Zero();  // what the control law asks for
  JointDynamicsState joints_;
  FourChannelState four_channel_;
  CoContractionState cocontraction_;
  double last_emg_t_s_ = NAN;
  bool have_emg_ = false, emg_frozen_ = false;
  double last_emg_host_s_ = 0.0;
  int64_t emg_rejected_ = 0;
  bool trial_running_ = false;
  ClutchRule clutch_ = ClutchRule::kOneActivationPerTrial;
  int64_t ignored_switches_ = 0;
  bool emg_drives() const { return settings_.scheme == ControlScheme::kFourChannelEmg; }
  // Whether the input the current scheme is driven by is fresh (the other may be stale).
  bool driving_input_fresh() const;
  bool aligning_ = false;
  bool alignment_finished_ = false;
  AlignmentProcedureState alignment_;
  bool calibrating_ = false;
  bool calibration_finished_ = false;
  CalibrationCaptureState capture_;
  void step_calibration(const ImuSample& raw);
  bool adjusting_emg_ = false;  // recording, or a proposal awaiting accept
  void step_emg_adjustment(double t_s, double u1, double u2, bool saturated);
  bool adjustment_finished_ = false;
  FourChannelAdjustmentState adjustment_;
  double last_dynamics_t_s_ = NAN;
  void apply_command(double t_s);
  bool active_ = false;
  bool frozen_ = false;
  bool have_sample_ = false;
  int64_t last_device_time_us_ = 0;
  double last_sample_host_s_ = 0.0;
  double rate_hz_ = 0.0;
  int64_t rejected_ = 0;
  SequenceStats sequence_;
  std::string reason_ = "waiting for IMU samples";
};

}  // namespace forearm

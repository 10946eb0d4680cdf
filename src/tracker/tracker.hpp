#pragma once
// The tracker's logic as plain code: orientation integration, the control law with activation,
// and the safety hold. The node (tracker_node) feeds it samples, commands and the time, and
// publishes what it returns; nothing here touches the bus or a clock.
//
// Safety (docs/design.md): set-points never leave the joint limits; a non-finite sample is
// rejected; when samples stop for longer than stale_after_s the set-point freezes and control
// deactivates, and the status says why.
//
// Calibration (thesis §5.1, eq. 3.2-3.5): with a calibration in effect every raw sample is
// corrected before the orientation filter, the bias estimator and the alignment see it; the
// gyro's temperature model goes to the bias estimator (imu_calibration.hpp,
// apply_calibration_except_gyro_temperature). The guided capture (calibration_capture.hpp) records
// raw samples, solves, and puts its result in effect from the next sample on.

#include "common/imu_sample.hpp"
#include "orientation/orientation_control.hpp"
#include "orientation/orientation_estimator.hpp"
#include "orientation/orientation_integration.hpp"
#include "orientation/alignment_procedure.hpp"
#include "calibration/calibration_capture.hpp"
#include "calibration/imu_calibration.hpp"
#include "orientation/cocontraction.hpp"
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

struct TrackerSettings {
  ControlScheme scheme = ControlScheme::kImuOrientation;
  FourChannelSettings four_channel;
  bool emg_cocontraction_activation = false;  // a co-contraction toggles the IMU control
  CoContractionSettings cocontraction;
  JointDynamicsSettings prosthesis;  // instantaneous by default, as in the thesis
  AlignmentProcedureSettings alignment;
  CalibrationCaptureSettings calibration_capture;
  std::optional<ImuCalibration> calibration;   // in effect from the first sample; none: raw
  std::string calibration_id;                  // its name for TRACKER_STATUS ("" with none)
  Integrator integrator = Integrator::kEuler;  // the thesis' choice (§5.3.2)
  OrientationEstimatorSettings estimation;  // gyro bias estimator and the aided filters' settings
  OrientationControlSettings control;
  Quat q_sb = Quat::Identity();  // sensor-to-forearm alignment A_SB
  double stale_after_s = 0.05;   // no sample for this long: freeze
  double max_step_s = 0.1;       // a device-time step longer than this is a break
  // Readings no forearm makes and no wearable IMU can report (BMX055-class ranges are ±2000 °/s
  // and ±16 g): a glitch or a corrupt frame, rejected like a non-finite one.
  double max_rate_rad_s = 2500.0 * M_PI / 180.0;
  double max_accel_m_s2 = 20.0 * 9.80665;
};

enum class TrackerState { kWaitingForImu, kTracking, kActive, kFrozen, kAligning, kCalibrating };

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

  // One sample of the two electrodes' envelopes (V) at device time t_s: drives the four-channel
  // control, or detects a co-contraction that toggles the IMU control. The output's
  // `activation_changed` says whether it did.
  struct EmgOutput {
    Vec2 phi_rad = Vec2::Zero();
    bool active = false;
    bool activation_changed = false;
    int joint = 0;  // four-channel control: the joint it drives now
    double velocity_rad_s = 0.0;
  };
  EmgOutput on_emg(double t_s, double u1_v, double u2_v);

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
  // Puts a calibration in effect (or none); the gyro bias estimate starts again, since its units
  // change. id names it in the status.
  void set_calibration(std::optional<ImuCalibration> calibration, const std::string& id);
  const std::optional<ImuCalibration>& calibration() const { return settings_.calibration; }
  const std::string& calibration_id() const { return settings_.calibration_id; }

  // Control mode on: stores q(t_a) and φ0 = the set-point held now (eq. 5.17, 5.21).
  void activate(const std::string& why);
  void deactivate(const std::string& why);
  void set_rotation_only(bool rotation_only);
  // Moves the set-point to phi_rad (clamped to the joint limits), e.g. to a prosthesis trial's
  // start configuration; a running activation continues from there (φ0 = phi_rad, q(t_a) now).
  void set_setpoint(const Vec2& phi_rad);
  void reset_setpoint() { set_setpoint(Vec2::Zero()); }

  // Call regularly with the host time; freezes when samples have gone stale. Returns true when
  // this call froze the output.
  bool check_stale(double now_s);
  // "" for a plausible sample, else why not ("implausible (|gyro| … > …)").
  std::string implausibility(const ImuSample& sample) const;

  TrackerState state() const;
  bool control_active() const { return active_; }
  const std::string& reason() const { return reason_; }
  const SequenceStats& sequence() const { return sequence_; }
  int64_t rejected() const { return rejected_; }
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
  bool aligning_ = false;
  bool alignment_finished_ = false;
  AlignmentProcedureState alignment_;
  bool calibrating_ = false;
  bool calibration_finished_ = false;
  CalibrationCaptureState capture_;
  void step_calibration(const ImuSample& raw);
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

#include "tracker/tracker_node.hpp"

#include "bus/clock.hpp"
#include "bus/convert.hpp"
#include "bus/message_names.hpp"
#include "bus/shutdown.hpp"

#include "calibration/calibration_file.hpp"
#include "orientation/four_channel_config.hpp"

#include "forearm/alignment_t.hpp"
#include "forearm/calibration_t.hpp"
#include "forearm/control_cmd_t.hpp"
#include "forearm/emg_sample_t.hpp"
#include "forearm/imu_sample_t.hpp"
#include "forearm/orientation_t.hpp"
#include "forearm/setpoint_t.hpp"
#include "forearm/task_state_t.hpp"
#include "forearm/tracker_status_t.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>

namespace forearm {
namespace {

// "sim:7" → "calibration-sim_7.json": a serial may hold characters a file name should not.
std::string default_calibration_path(const std::string& serial) {
  std::string name = serial.empty() ? "unknown" : serial;
  for (char& c : name) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) c = '_';
  }
  return "calibration-" + name + ".json";
}

int8_t status_state(TrackerState s) {
  switch (s) {
    case TrackerState::kWaitingForImu:
      return tracker_status_t::STATE_WAITING_FOR_IMU;
    case TrackerState::kTracking:
      return tracker_status_t::STATE_TRACKING;
    case TrackerState::kActive:
      return tracker_status_t::STATE_ACTIVE;
    case TrackerState::kFrozen:
      return tracker_status_t::STATE_FROZEN;
    case TrackerState::kAligning:
      return tracker_status_t::STATE_ALIGNING;
    case TrackerState::kCalibrating:
      return tracker_status_t::STATE_CALIBRATING;
    case TrackerState::kAdjustingEmg:
      return tracker_status_t::STATE_ADJUSTING_EMG;
  }
  return tracker_status_t::STATE_WAITING_FOR_IMU;
}

int8_t status_reason(TrackerReason r) {
  switch (r) {
    case TrackerReason::kWaitingForImu:
      return tracker_status_t::REASON_WAITING_FOR_IMU;
    case TrackerReason::kTracking:
      return tracker_status_t::REASON_TRACKING;
    case TrackerReason::kActivated:
      return tracker_status_t::REASON_ACTIVATED;
    case TrackerReason::kDeactivated:
      return tracker_status_t::REASON_DEACTIVATED;
    case TrackerReason::kActivationRefusedProcedure:
      return tracker_status_t::REASON_ACTIVATION_REFUSED_PROCEDURE;
    case TrackerReason::kActivationRefusedInput:
      return tracker_status_t::REASON_ACTIVATION_REFUSED_INPUT;
    case TrackerReason::kSwitchIgnored:
      return tracker_status_t::REASON_SWITCH_IGNORED;
    case TrackerReason::kImuRejected:
      return tracker_status_t::REASON_IMU_REJECTED;
    case TrackerReason::kImuTimeJump:
      return tracker_status_t::REASON_IMU_TIME_JUMP;
    case TrackerReason::kImuStale:
      return tracker_status_t::REASON_IMU_STALE;
    case TrackerReason::kImuResumed:
      return tracker_status_t::REASON_IMU_RESUMED;
    case TrackerReason::kEmgRejected:
      return tracker_status_t::REASON_EMG_REJECTED;
    case TrackerReason::kEmgStale:
      return tracker_status_t::REASON_EMG_STALE;
    case TrackerReason::kEmgResumed:
      return tracker_status_t::REASON_EMG_RESUMED;
    case TrackerReason::kAlignmentStarted:
      return tracker_status_t::REASON_ALIGNMENT_STARTED;
    case TrackerReason::kAlignmentProgress:
      return tracker_status_t::REASON_ALIGNMENT_PROGRESS;
    case TrackerReason::kAlignmentAccepted:
      return tracker_status_t::REASON_ALIGNMENT_ACCEPTED;
    case TrackerReason::kAlignmentRefused:
      return tracker_status_t::REASON_ALIGNMENT_REFUSED;
    case TrackerReason::kAlignmentCancelled:
      return tracker_status_t::REASON_ALIGNMENT_CANCELLED;
    case TrackerReason::kCalibrationStarted:
      return tracker_status_t::REASON_CALIBRATION_STARTED;
    case TrackerReason::kCalibrationProgress:
      return tracker_status_t::REASON_CALIBRATION_PROGRESS;
    case TrackerReason::kCalibrationSolved:
      return tracker_status_t::REASON_CALIBRATION_SOLVED;
    case TrackerReason::kCalibrationRefused:
      return tracker_status_t::REASON_CALIBRATION_REFUSED;
    case TrackerReason::kCalibrationCancelled:
      return tracker_status_t::REASON_CALIBRATION_CANCELLED;
    case TrackerReason::kEmgAdjustmentStarted:
      return tracker_status_t::REASON_EMG_ADJUSTMENT_STARTED;
    case TrackerReason::kEmgAdjustmentProgress:
      return tracker_status_t::REASON_EMG_ADJUSTMENT_PROGRESS;
    case TrackerReason::kEmgAdjustmentProposed:
      return tracker_status_t::REASON_EMG_ADJUSTMENT_PROPOSED;
    case TrackerReason::kEmgAdjustmentRefused:
      return tracker_status_t::REASON_EMG_ADJUSTMENT_REFUSED;
    case TrackerReason::kEmgAdjustmentCancelled:
      return tracker_status_t::REASON_EMG_ADJUSTMENT_CANCELLED;
    case TrackerReason::kEmgAdjustmentAccepted:
      return tracker_status_t::REASON_EMG_ADJUSTMENT_ACCEPTED;
    case TrackerReason::kEmgAdjustmentNotAccepted:
      return tracker_status_t::REASON_EMG_ADJUSTMENT_NOT_ACCEPTED;
    case TrackerReason::kEmgAdjustmentNoProposal:
      return tracker_status_t::REASON_EMG_ADJUSTMENT_NO_PROPOSAL;
  }
  return tracker_status_t::REASON_WAITING_FOR_IMU;
}

class TrackerNode {
  using Procedure = Tracker::Procedure;

 public:
  explicit TrackerNode(const TrackerNodeSettings& s)
      : settings_(s),
        channels_(s.bus.channels()),
        lcm_(bus::open_lcm(s.bus.lcm_url)),
        tracker_(s.tracker) {
    if (!s.startup_note.empty())
      std::fprintf(stderr, "forearm-track: %s\n", s.startup_note.c_str());
    bus::subscribe(*lcm_, channels_.imu(), &TrackerNode::on_imu, this);
    bus::subscribe(*lcm_, channels_.control_cmd(), &TrackerNode::on_command, this);
    bus::subscribe(*lcm_, channels_.emg(), &TrackerNode::on_emg, this);
    bus::subscribe(*lcm_, channels_.task_state(), &TrackerNode::on_task_state, this);
    setpoint_.source = "forearm-track";
    setpoint_.mode = setpoint_t::MODE_IMU_ORIENTATION;
    orientation_.filter = filter_name(s.tracker.filter);
    calibration_file_ = s.calibration_file;
  }

  TrackerNodeReport run() {
    const double start = bus::monotonic_s();
    double next_status = start;
    if (tracker_.calibration()) publish_calibration();
    while (!bus::shutdown_requested()) {
      if (settings_.duration_s > 0 && bus::monotonic_s() - start > settings_.duration_s) break;
      // Short timeout: staleness must be noticed within a few ms of the limit.
      lcm_->handleTimeout(5);
      const double now = bus::monotonic_s();
      if (tracker_.check_stale(now)) {  // announce the freeze, and why, at once
        publish_setpoint(now);
        publish_status(now);
        was_active_ = false;
      }
      if (now >= next_status) {
        publish_status(now);
        next_status = now + settings_.status_period_s;
      }
    }
    // Drain what is already queued so the last samples of a run are not lost at shutdown.
    while (lcm_->handleTimeout(20) > 0) {}
    publish_status(bus::monotonic_s());
    const auto& seq = tracker_.sequence();
    return {seq.received, seq.gaps, seq.missing, tracker_.rejected()};
  }

 private:
  void on_imu(const lcm::ReceiveBuffer*, const std::string&, const imu_sample_t* m) {
    last_sample_utime_ = m->utime;
    last_sample_seq_ = m->seq;
    imu_simulated_ = (m->flags & imu_sample_t::FLAG_SIMULATED) != 0;
    if (m->device_id != device_id_) on_device(m->device_id);
    const TrackerOutput out = tracker_.on_imu(bus::from_message(*m), m->seq, bus::monotonic_s());
    orientation_.utime = bus::host_utime();
    orientation_.seq = orientation_seq_++;
    orientation_.sample_utime = m->utime;
    orientation_.sample_seq = m->seq;
    to_wxyz(out.q_ns, orientation_.q_ns);
    to_wxyz(out.q_ns * tracker_.settings().q_sb, orientation_.q_nb);
    orientation_.has_position = false;
    lcm_->publish(channels_.orientation(), &orientation_);
    on_finished(tracker_.take_finished());
    // Under the four-channel control the set-point moves with the EMG samples instead.
    if (tracker_.settings().scheme == ControlScheme::kImuOrientation)
      publish_setpoint(bus::monotonic_s());
    // Control switched off by the safety logic (a bad sample, a clock jump): say why at once,
    // not with the next periodic status.
    if (was_active_ && !tracker_.control_active()) publish_status(bus::monotonic_s());
    was_active_ = tracker_.control_active();
  }

  void on_emg(const lcm::ReceiveBuffer*, const std::string&, const emg_sample_t* m) {
    emg_simulated_ = (m->flags & emg_sample_t::FLAG_SIMULATED) != 0;
    if (m->num_channels < 2 || m->envelope_v.size() < 2) return;
    const bool missing_flagged = (m->flags & emg_sample_t::FLAG_CHANNEL_MISSING) != 0;
    if (!missing_flagged && (std::isnan(m->envelope_v[0]) || std::isnan(m->envelope_v[1]))) {
      // NaN means "not measured" only with the flag; otherwise the source is broken.
      const bool was_active = tracker_.control_active();
      tracker_.reject_emg("sEMG sample " + std::to_string(m->seq) +
                          " has a NaN envelope without FLAG_CHANNEL_MISSING");
      if (was_active != tracker_.control_active()) {
        publish_setpoint(bus::monotonic_s());
        publish_status(bus::monotonic_s());
      }
      return;
    }
    const bool was_active = tracker_.control_active();
    last_envelope_v_[0] = m->envelope_v[0];
    last_envelope_v_[1] = m->envelope_v[1];
    const int steps_before = adjustment_steps_done();
    const Tracker::EmgOutput out =
        tracker_.on_emg(double(m->device_time_us) * 1e-6, m->envelope_v[0], m->envelope_v[1],
                        bus::monotonic_s(), (m->flags & emg_sample_t::FLAG_SATURATED) != 0);
    on_finished(tracker_.take_finished());
    // A new step of the adjustment: its guidance at once, not with the next periodic status.
    if (adjustment_steps_done() != steps_before) publish_status(bus::monotonic_s());
    emg_joint_ = int8_t(out.joint);
    emg_velocity_ = out.velocity_rad_s;
    if (tracker_.settings().scheme == ControlScheme::kFourChannelEmg) {
      last_sample_utime_ = m->utime;
      last_sample_seq_ = m->seq;
      publish_setpoint(bus::monotonic_s());
    }
    if (out.activation_changed || was_active != tracker_.control_active())
      publish_status(bus::monotonic_s());
  }

  // The end of a trial ends the control mode (§5.5: control deactivates after every trial); while
  // one runs, the task's clutch rule governs the participant's clicks.
  void on_task_state(const lcm::ReceiveBuffer*, const std::string&, const task_state_t* m) {
    const bool ended =
        m->phase == task_state_t::PHASE_SUCCESS || m->phase == task_state_t::PHASE_TIMEOUT;
    const bool running = m->phase == task_state_t::PHASE_WAITING ||
                         m->phase == task_state_t::PHASE_RUNNING ||
                         m->phase == task_state_t::PHASE_IN_TARGET;
    tracker_.set_trial_running(running, m->clutch == task_state_t::CLUTCH_FREE
                                            ? ClutchRule::kFree
                                            : ClutchRule::kOneActivationPerTrial);
    if (ended && !last_phase_ended_ && tracker_.control_active()) {
      tracker_.deactivate("trial " + std::to_string(m->trial) + " ended");
      publish_setpoint(bus::monotonic_s());
      publish_status(bus::monotonic_s());
    }
    last_phase_ended_ = ended;
  }

  void on_command(const lcm::ReceiveBuffer*, const std::string&, const control_cmd_t* m) {
    const std::string who = m->source.empty() ? "CONTROL_CMD" : m->source;
    const bool participant =
        bus::is_participant_click(m->source) &&
        (m->command == control_cmd_t::ACTIVATE || m->command == control_cmd_t::DEACTIVATE ||
         m->command == control_cmd_t::TOGGLE);
    if (participant) {
      const ParticipantSwitch request =
          m->command == control_cmd_t::ACTIVATE     ? ParticipantSwitch::kOn
          : m->command == control_cmd_t::DEACTIVATE ? ParticipantSwitch::kOff
                                                    : ParticipantSwitch::kToggle;
      if (!tracker_.participant_switch(request, who))
        std::fprintf(stderr, "forearm-track: %s (%lld ignored so far)\n", tracker_.reason().c_str(),
                     static_cast<long long>(tracker_.ignored_switches()));
      publish_status(bus::monotonic_s());
      return;
    }
    switch (m->command) {
      case control_cmd_t::ACTIVATE:
        tracker_.activate(who);
        break;
      case control_cmd_t::DEACTIVATE:
        tracker_.deactivate("requested by " + who);
        break;
      case control_cmd_t::TOGGLE:
        if (tracker_.control_active())
          tracker_.deactivate("toggled by " + who);
        else
          tracker_.activate(who);
        break;
      case control_cmd_t::SET_DOF:
        tracker_.set_rotation_only(m->dof == setpoint_t::DOF_ROTATION_ONLY);
        break;
      case control_cmd_t::RESET_SETPOINT:
        tracker_.reset_setpoint();
        break;
      case control_cmd_t::SET_SETPOINT:
        tracker_.set_setpoint(Vec2(m->setpoint_rad[0], m->setpoint_rad[1]));
        publish_setpoint(bus::monotonic_s());  // the task waits for the start to show
        break;
      case control_cmd_t::ALIGN_START:
        tracker_.start(Procedure::kAlignment);
        break;
      case control_cmd_t::ALIGN_CANCEL:
        tracker_.cancel(Procedure::kAlignment, "requested by " + who);
        break;
      case control_cmd_t::CALIBRATE_START:
        tracker_.start(Procedure::kCalibration);
        break;
      case control_cmd_t::CALIBRATE_CANCEL:
        tracker_.cancel(Procedure::kCalibration, "requested by " + who);
        break;
      case control_cmd_t::EMG_ADJUST_START:
        tracker_.start(Procedure::kEmgAdjustment);
        break;
      case control_cmd_t::EMG_ADJUST_CANCEL:
        tracker_.cancel(Procedure::kEmgAdjustment, "requested by " + who);
        break;
      case control_cmd_t::EMG_ADJUST_ACCEPT:
        accept_emg_adjustment(m->argument, who);
        break;
      case control_cmd_t::SET_MODE:
        if (m->mode == setpoint_t::MODE_FOUR_CHANNEL_EMG)
          tracker_.set_scheme(ControlScheme::kFourChannelEmg);
        else if (m->mode == setpoint_t::MODE_IMU_ORIENTATION)
          tracker_.set_scheme(ControlScheme::kImuOrientation);
        break;
      default:
        return;  // commands for other nodes (e.g. the viz's CAPTURE_FRAME)
    }
    publish_status(bus::monotonic_s());
  }

  // What a procedure's result asks of the bus: the alignment and the calibration are published
  // (and the calibration saved); the sEMG proposal or refusal is said on stderr for the log.
  void on_finished(Procedure p) {
    switch (p) {
      case Procedure::kAlignment:
        publish_alignment();
        break;
      case Procedure::kCalibration:
        finish_calibration();
        break;
      case Procedure::kEmgAdjustment:
        std::fprintf(stderr, "forearm-track: %s\n", tracker_.reason().c_str());
        break;
      case Procedure::kNone:
        break;
    }
  }

  // -1 when no adjustment runs; the steps done (a refusal counts as one more) otherwise.
  int adjustment_steps_done() const {
    if (tracker_.procedure() != Procedure::kEmgAdjustment) return -1;
    return four_channel_adjustment_steps_done(tracker_.emg_adjustment_progress());
  }

  // The proposal with the conductor's changes (a JSON object in the command's argument) in
  // effect, and saved as the participant's EMG config with the rule and the levels measured. A
  // refused accept says why in the status; the thresholds in effect stay.
  void accept_emg_adjustment(const std::string& changes, const std::string& who) {
    const FourChannelAdjustmentResult proposal = tracker_.emg_adjustment_progress().result;
    if (!tracker_.accept_emg_adjustment_changes(changes, who)) {
      std::fprintf(stderr, "forearm-track: %s\n", tracker_.reason().c_str());
      return;
    }
    const std::string note = "forearm-track sEMG adjustment, " + bus::utc_now() +
                             (changes.empty() ? "" : ", changed by " + who + ": " + changes);
    const std::string path =
        settings_.emg_config_out.empty() ? "emg-config.json" : settings_.emg_config_out;
    try {
      save_four_channel_config(path, tracker_.settings().four_channel, note, &proposal);
      std::fprintf(stderr, "forearm-track: %s; saved to %s\n", tracker_.reason().c_str(),
                   path.c_str());
    } catch (const std::exception& e) {
      // In effect all the same; the conductor must know it will not survive a restart.
      std::fprintf(stderr, "forearm-track: error: %s\n", e.what());
    }
  }

  void publish_setpoint(double now) {
    setpoint_.utime = bus::host_utime();
    setpoint_.seq = setpoint_seq_++;
    setpoint_.sample_utime = last_sample_utime_;
    setpoint_.sample_seq = last_sample_seq_;
    setpoint_.phi_rad[0] = tracker_.setpoint().x();
    setpoint_.phi_rad[1] = tracker_.setpoint().y();
    setpoint_.active = tracker_.control_active();
    setpoint_.frozen = tracker_.state() == TrackerState::kFrozen;
    setpoint_.dof = tracker_.settings().control.rotation_only ? setpoint_t::DOF_ROTATION_ONLY
                                                              : setpoint_t::DOF_BOTH;
    const bool emg = tracker_.settings().scheme == ControlScheme::kFourChannelEmg;
    setpoint_.mode = emg ? setpoint_t::MODE_FOUR_CHANNEL_EMG : setpoint_t::MODE_IMU_ORIENTATION;
    setpoint_.emg_joint = emg ? emg_joint_ : 0;
    setpoint_.velocity_rad_s[0] = emg && emg_joint_ == 0 ? emg_velocity_ : 0.0;
    setpoint_.velocity_rad_s[1] = emg && emg_joint_ == 1 ? emg_velocity_ : 0.0;
    lcm_->publish(channels_.setpoint(), &setpoint_);
  }

  void publish_alignment() {
    const AlignmentResult& r = tracker_.alignment_result();
    const AlignmentProcedureState& p = tracker_.alignment_progress();
    alignment_t m{};
    m.utime = bus::host_utime();
    m.seq = alignment_seq_++;
    m.accepted = r.accepted;
    m.reason = r.reason;
    m.alignment_id = r.accepted ? "aligned@" + std::to_string(m.utime) : "";
    if (r.accepted) alignment_id_ = m.alignment_id;
    to_wxyz(r.accepted ? r.q_sb : tracker_.settings().q_sb, m.q_sb);
    m.axis_angle_deg = r.axis_angle_deg;
    m.stillness_vertical_rad_s = p.poses[0].rms_gyro_rad_s;
    m.stillness_horizontal_rad_s = p.poses[1].rms_gyro_rad_s;
    lcm_->publish(channels_.alignment(), &m);
    publish_status(bus::monotonic_s());
  }

  // A calibration is per device: say so when the samples come from another one. A warning, not
  // a stop: the tracker is supervised by forearm-lab mid-session, and a neighbouring device's
  // calibration is still closer to the truth than none; the status keeps saying it.
  void on_device(const std::string& id) {
    device_id_ = id;
    const auto& c = tracker_.calibration();
    if (!c || c->device_serial == id || c->device_serial == "unknown" || c->device_serial.empty()) {
      serial_warning_.clear();
      return;
    }
    serial_warning_ = "calibration " + tracker_.calibration_id() + " is for device '" +
                      c->device_serial + "' but samples come from '" + id + "'";
    std::fprintf(stderr, "forearm-track: warning: %s\n", serial_warning_.c_str());
  }

  void finish_calibration() {
    const auto& c = tracker_.calibration();
    const CalibrationCaptureState& p = tracker_.calibration_progress();
    if (!p.solved || !c) {
      std::fprintf(stderr, "forearm-track: %s\n", tracker_.reason().c_str());
      publish_status(bus::monotonic_s());
      return;
    }
    ImuCalibration saved = *c;
    saved.device_serial = device_id_.empty() ? "unknown" : device_id_;
    saved.created_utc = bus::utc_now();
    const std::string path = settings_.calibration_out.empty()
                                 ? default_calibration_path(saved.device_serial)
                                 : settings_.calibration_out;
    const std::string id = calibration_id(saved);
    tracker_.set_calibration(saved, id);
    serial_warning_.clear();
    try {
      save_calibration_file(path, saved);
      calibration_file_ = path;
      std::fprintf(stderr, "forearm-track: calibration %s solved from %d poses, saved to %s\n",
                   id.c_str(), saved.poses, path.c_str());
    } catch (const std::exception& e) {
      // In effect all the same; the operator must know it will not survive a restart.
      calibration_file_.clear();
      std::fprintf(stderr, "forearm-track: error: calibration %s not saved: %s\n", id.c_str(),
                   e.what());
    }
    publish_calibration();
    publish_status(bus::monotonic_s());
  }

  void publish_calibration() {
    const ImuCalibration& c = *tracker_.calibration();
    calibration_t m{};
    m.utime = bus::host_utime();
    m.seq = calibration_seq_++;
    m.device_id = c.device_serial;
    m.calibration_id = tracker_.calibration_id();
    m.file_path = calibration_file_;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        m.accel_misalignment[3 * i + j] = c.accel.misalignment(i, j);
        m.gyro_misalignment[3 * i + j] = c.gyro.misalignment(i, j);
      }
      m.accel_scale[i] = c.accel.scale[i];
      m.accel_bias_m_s2[i] = c.accel.bias[i];
      m.gyro_scale[i] = c.gyro.scale[i];
      m.gyro_bias_rad_s[i] = c.gyro.bias[i];
    }
    m.temperature_ref_c = c.temperature.present ? c.temperature.reference_c : NAN;
    m.temp_poly_len = c.temperature.present ? 3 : 0;
    for (int k = 0; k < m.temp_poly_len; ++k) {
      const Vec3& v = c.temperature.gyro_rad_s[k];
      m.gyro_bias_temp_poly.push_back({v.x(), v.y(), v.z()});
    }
    m.g_m_s2 = c.g_m_s2;
    m.num_poses = c.poses;
    m.accel_mae_before_m_s2 = c.accel_mae_before_m_s2;
    m.accel_mae_after_m_s2 = c.accel_mae_after_m_s2;
    lcm_->publish(channels_.calibration(), &m);
  }

  void publish_status(double now) {
    tracker_status_t m{};
    m.utime = bus::host_utime();
    m.seq = status_seq_++;
    m.state = status_state(tracker_.state());
    m.control_active = tracker_.control_active();
    m.mode = tracker_.settings().scheme == ControlScheme::kFourChannelEmg
                 ? setpoint_t::MODE_FOUR_CHANNEL_EMG
                 : setpoint_t::MODE_IMU_ORIENTATION;
    m.reason = tracker_.reason();
    m.reason_code = status_reason(tracker_.reason_code());
    m.imu_rate_hz = tracker_.rate_hz();
    const double age = tracker_.sample_age_s(now);
    m.sample_age_ms = std::isfinite(age) ? age * 1e3 : -1.0;
    const auto& seq = tracker_.sequence();
    m.samples_received = seq.received;
    m.samples_rejected = tracker_.rejected();
    m.gaps = seq.gaps;
    m.samples_missing = seq.missing;
    m.samples_out_of_order = seq.out_of_order;
    m.filter = filter_name(tracker_.settings().filter);
    m.alignment_id = alignment_id_;
    m.calibration_id = tracker_.calibration_id();
    m.imu_simulated = imu_simulated_;
    m.emg_simulated = emg_simulated_;
    const Procedure procedure = tracker_.procedure();
    if (!serial_warning_.empty() && procedure != Procedure::kCalibration)
      m.reason = serial_warning_ + "; " + m.reason;
    if (procedure == Procedure::kCalibration) {
      const CalibrationCaptureState& p = tracker_.calibration_progress();
      const CalibrationCaptureSettings& cs = tracker_.settings().calibration_capture;
      m.step_done = int32_t(p.poses.size());
      m.step_total = p.target;
      m.guidance = calibration_capture_guidance(cs, p);
      const Vec3 up = calibration_capture_next_up(p);
      for (int i = 0; i < 3; ++i) m.guidance_direction_s[i] = up[i];
      m.poses_rejected = p.rejected;
      m.direction_coverage = p.check.coverage;
    }
    const FourChannelAdjustmentState& adjustment = tracker_.emg_adjustment_progress();
    const FourChannelSettings& thresholds =
        procedure == Procedure::kEmgAdjustment && adjustment.step == AdjustmentStep::kProposed
            ? adjustment.result.proposal
            : tracker_.settings().four_channel;
    m.emg_envelope_v[0] = last_envelope_v_[0];
    m.emg_envelope_v[1] = last_envelope_v_[1];
    m.emg_u_on_v = thresholds.u_on_v;
    m.emg_u_high_v = thresholds.u_high_v;
    m.emg_t_s = thresholds.t_s;
    if (procedure == Procedure::kEmgAdjustment) {
      m.step_done = adjustment_steps_done();
      m.step_total = kFourChannelAdjustmentSteps;
      m.guidance = four_channel_adjustment_guidance(tracker_.settings().emg_adjustment,
                                                    tracker_.emg_adjustment_progress());
    }
    if (procedure == Procedure::kAlignment) {
      m.step_done = tracker_.alignment_progress().poses_captured;
      m.step_total = 2;
      m.guidance = alignment_guidance(tracker_.alignment_progress());
    }
    lcm_->publish(channels_.tracker_status(), &m);
  }

  TrackerNodeSettings settings_;
  bus::Channels channels_;
  std::unique_ptr<lcm::LCM> lcm_;
  Tracker tracker_;
  orientation_t orientation_{};
  setpoint_t setpoint_{};
  int64_t orientation_seq_ = 0, setpoint_seq_ = 0, status_seq_ = 0;
  int64_t last_sample_utime_ = 0, last_sample_seq_ = -1;
  int8_t emg_joint_ = 0;
  double last_envelope_v_[2] = {NAN, NAN};
  double emg_velocity_ = 0.0;
  bool was_active_ = false;                             // control on after the previous sample
  bool imu_simulated_ = false, emg_simulated_ = false;  // FLAG_SIMULATED of the latest samples
  bool last_phase_ended_ = false;
  int64_t alignment_seq_ = 0;
  std::string alignment_id_;
  int64_t calibration_seq_ = 0;
  std::string calibration_file_, device_id_, serial_warning_;
};

}  // namespace

TrackerNodeReport run_tracker_node(const TrackerNodeSettings& settings) {
  TrackerNode node(settings);
  return node.run();
}

}  // namespace forearm

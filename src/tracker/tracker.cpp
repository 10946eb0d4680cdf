#include "tracker/tracker.hpp"

#include "calibration/calibration_file.hpp"
#include "orientation/four_channel_config.hpp"

#include <cmath>
#include <cstdio>

namespace forearm {
namespace {

// How the reasons name a procedure, and the code of its cancellation.
struct ProcedureWords {
  const char* name;
  TrackerReason cancelled;
};

ProcedureWords words(Tracker::Procedure p) {
  switch (p) {
    case Tracker::Procedure::kAlignment:
      return {"alignment", TrackerReason::kAlignmentCancelled};
    case Tracker::Procedure::kCalibration:
      return {"calibration", TrackerReason::kCalibrationCancelled};
    case Tracker::Procedure::kEmgAdjustment:
      return {"sEMG adjustment", TrackerReason::kEmgAdjustmentCancelled};
    case Tracker::Procedure::kNone:
      break;
  }
  return {"", TrackerReason::kTracking};
}

}  // namespace

Tracker::Tracker(TrackerSettings settings) : settings_(std::move(settings)) {
  validate(settings_.four_channel);  // four_channel_step relies on it
  settings_.q_sb.normalize();
  set_calibration(settings_.calibration, settings_.calibration_id);
}

void Tracker::say(TrackerReason code, std::string reason) {
  reason_code_ = code;
  reason_ = std::move(reason);
}

void Tracker::set_calibration(std::optional<ImuCalibration> calibration, const std::string& id) {
  settings_.calibration = std::move(calibration);
  settings_.calibration_id = settings_.calibration ? id : "";
  auto& bias = settings_.estimation.bias;
  bias.temperature_bias = nullptr;
  if (settings_.calibration && settings_.calibration->temperature.present) {
    bias.temperature_bias = [c = *settings_.calibration](double temperature_c) {
      return gyro_temperature_bias(c, temperature_c);
    };
  }
  // Estimates made in the old units would be wrong by the change of T K and b: learn afresh.
  estimator_.bias = {};
  estimator_.mahony.bias_rad_s.setZero();
  estimator_.ekf.bias_rad_s.setZero();
}

void Tracker::start(Procedure p) {
  if (p == Procedure::kNone) return;
  const std::string started = std::string(words(p).name) + " started";
  if (control_active()) deactivate(started);
  cancel(procedure_, started);
  procedure_ = p;
  finished_ = Procedure::kNone;
  switch (p) {
    case Procedure::kAlignment:
      alignment_ = {};
      say(TrackerReason::kAlignmentStarted, alignment_guidance(alignment_));
      break;
    case Procedure::kCalibration:
      calibration_capture_start(settings_.calibration_capture, capture_);
      say(TrackerReason::kCalibrationStarted, started);
      break;
    case Procedure::kEmgAdjustment:
      four_channel_adjustment_start(adjustment_);
      settings_.emg_adjustment.base = settings_.four_channel;  // v_max and the second mode stay
      say(TrackerReason::kEmgAdjustmentStarted,
          four_channel_adjustment_guidance(settings_.emg_adjustment, adjustment_));
      break;
    case Procedure::kNone:
      break;
  }
}

void Tracker::cancel(Procedure p, const std::string& why) {
  if (p == Procedure::kNone || p != procedure_) return;
  // The capture and the adjustment hold every sample they recorded; the alignment, two poses.
  if (p == Procedure::kCalibration) capture_.samples = {};
  if (p == Procedure::kEmgAdjustment) four_channel_adjustment_start(adjustment_);
  procedure_ = Procedure::kNone;
  say(words(p).cancelled, std::string(words(p).name) + " cancelled: " + why);
}

void Tracker::finish(TrackerReason code, std::string reason, bool awaits_accept) {
  finished_ = procedure_;
  if (!awaits_accept) procedure_ = Procedure::kNone;
  say(code, std::move(reason));
}

void Tracker::step_alignment(const ImuSample& sample, double dt) {
  const AlignmentEvent e =
      alignment_step(settings_.alignment, alignment_, sample.gyro_rad_s, sample.accel_m_s2, dt);
  if (e == AlignmentEvent::kAccepted) {
    settings_.q_sb = alignment_.result.q_sb;
    finish(TrackerReason::kAlignmentAccepted,
           "alignment accepted (axes " +
               std::to_string(int(std::lround(alignment_.result.axis_angle_deg))) + " deg apart)");
  } else if (e == AlignmentEvent::kRefused) {
    finish(TrackerReason::kAlignmentRefused, "alignment refused: " + alignment_.result.reason);
  } else {
    say(TrackerReason::kAlignmentProgress, alignment_guidance(alignment_));
  }
}

void Tracker::step_calibration(const ImuSample& raw) {
  const CaptureEvent e = calibration_capture_step(settings_.calibration_capture, capture_, raw);
  if (e == CaptureEvent::kSolved) {
    ImuCalibration c = capture_.result.calibration();
    c.source = "forearm-track live capture (" + std::to_string(c.poses) + " poses)";
    const std::string id = forearm::calibration_id(c);
    set_calibration(std::move(c), id);
    finish(TrackerReason::kCalibrationSolved, "calibration solved from " +
                                                  std::to_string(capture_.result.accel.poses) +
                                                  " poses and in effect");
  } else if (e == CaptureEvent::kFailed) {
    finish(TrackerReason::kCalibrationRefused, "calibration refused: " + capture_.note);
  } else if (e != CaptureEvent::kNone) {
    say(TrackerReason::kCalibrationProgress,
        "calibration: " + std::to_string(capture_.poses.size()) + " of " +
            std::to_string(capture_.target) + " poses" +
            (capture_.note.empty() ? "" : "; " + capture_.note));
  }
}

void Tracker::step_emg_adjustment(double t_s, double u1, double u2, bool saturated) {
  const int contractions = adjustment_.contractions;
  const AdjustmentEvent e =
      four_channel_adjustment_step(settings_.emg_adjustment, adjustment_, t_s, u1, u2, saturated);
  // A counted contraction is no event of the procedure, but the guidance's "(n of 3)" moves on.
  if (e == AdjustmentEvent::kNone && adjustment_.contractions == contractions) return;
  std::string guidance = four_channel_adjustment_guidance(settings_.emg_adjustment, adjustment_);
  if (e == AdjustmentEvent::kProposed)
    finish(TrackerReason::kEmgAdjustmentProposed, std::move(guidance), true);
  else if (e == AdjustmentEvent::kRefused)
    finish(TrackerReason::kEmgAdjustmentRefused, std::move(guidance));
  else
    say(TrackerReason::kEmgAdjustmentProgress, std::move(guidance));
}

bool Tracker::accept_emg_adjustment(const FourChannelSettings& s) {
  if (procedure_ != Procedure::kEmgAdjustment || adjustment_.step != AdjustmentStep::kProposed) {
    say(TrackerReason::kEmgAdjustmentNoProposal, "sEMG adjustment: no proposal to accept");
    return false;
  }
  try {
    validate_adjustment(s);
  } catch (const std::invalid_argument& e) {
    say(TrackerReason::kEmgAdjustmentNotAccepted,
        std::string("sEMG adjustment not accepted: ") + e.what() + "; the proposal still waits");
    return false;
  }
  settings_.four_channel = s;
  four_channel_ = {};
  procedure_ = Procedure::kNone;
  for (auto& r : adjustment_.recorded) r = {};
  char text[160];
  std::snprintf(text, sizeof text,
                "sEMG adjustment accepted: U_on %.3f V, U_high %.3f V, t_s %.2f s in effect",
                s.u_on_v, s.u_high_v, s.t_s);
  say(TrackerReason::kEmgAdjustmentAccepted, text);
  return true;
}

bool Tracker::accept_emg_adjustment_changes(const std::string& changes, const std::string& who) {
  if (procedure_ != Procedure::kEmgAdjustment || adjustment_.step != AdjustmentStep::kProposed)
    return accept_emg_adjustment(adjustment_.result.proposal);  // refused: nothing to accept
  FourChannelSettings s;
  try {
    s = apply_adjustment_changes(changes, "EMG_ADJUST_ACCEPT from " + who,
                                 adjustment_.result.proposal);
  } catch (const std::runtime_error& e) {
    say(TrackerReason::kEmgAdjustmentNotAccepted,
        std::string("sEMG adjustment not accepted: ") + e.what() + "; the proposal still waits");
    return false;
  }
  return accept_emg_adjustment(s);
}

std::string Tracker::implausibility(const ImuSample& s) const {
  char text[96];
  if (s.gyro_rad_s.norm() > settings_.max_rate_rad_s) {
    std::snprintf(text, sizeof text, "implausible (|gyro| %.0f deg/s > %.0f)",
                  rad_to_deg(s.gyro_rad_s.norm()), rad_to_deg(settings_.max_rate_rad_s));
    return text;
  }
  if (s.accel_m_s2.norm() > settings_.max_accel_m_s2) {
    std::snprintf(text, sizeof text, "implausible (|accel| %.0f m/s^2 > %.0f)", s.accel_m_s2.norm(),
                  settings_.max_accel_m_s2);
    return text;
  }
  return "";
}

TrackerOutput Tracker::on_imu(const ImuSample& raw, int64_t seq, double now_s) {
  record_sequence(sequence_, seq);
  TrackerOutput out;
  // The capture needs raw readings.
  if (is_finite(raw) && procedure_ == Procedure::kCalibration) step_calibration(raw);
  const ImuSample sample =
      settings_.calibration && is_finite(raw)
          ? apply_calibration_except_gyro_temperature(*settings_.calibration, raw)
          : raw;
  const std::string implausible = is_finite(sample) ? implausibility(sample) : "non-finite";
  if (!implausible.empty()) {
    ++rejected_;
    if (control_active() && !emg_drives())
      deactivate(implausible + " IMU sample: set-point frozen, control off");
    imu_ = Watch::kFrozen;
    say(TrackerReason::kImuRejected,
        implausible + " IMU sample rejected (seq " + std::to_string(seq) + ")");
  } else {
    const double dt =
        last_device_time_us_ ? double(sample.device_time_us - *last_device_time_us_) * 1e-6 : 0.0;
    if (last_device_time_us_ && dt > 0.0 && dt <= settings_.max_step_s) {
      q_ns_ = orientation_step(settings_.filter, settings_.estimation, estimator_, sample, dt);
      rate_hz_ = rate_hz_ == 0.0 ? 1.0 / dt : 0.99 * rate_hz_ + 0.01 / dt;
      out.integrated = true;
    } else if (last_device_time_us_) {
      // A jump in device time (device restart, long gap) cannot be integrated honestly.
      if (control_active() && !emg_drives())
        deactivate("IMU device time jumped by " + std::to_string(dt) + " s: control off");
      say(TrackerReason::kImuTimeJump, "IMU device time jumped by " + std::to_string(dt) + " s");
    }
    if (procedure_ == Procedure::kAlignment && out.integrated) step_alignment(sample, dt);
    if (!out.integrated)
      q_ns_ = orientation_restart(settings_.filter, settings_.estimation, estimator_, sample);
    if (imu_ != Watch::kFresh) {
      // Keep the cause: the next sample comes within milliseconds, before any status is sent.
      if (!control_active()) {
        if (imu_ == Watch::kFrozen)
          say(TrackerReason::kImuResumed, "IMU samples resumed; control is off (" + reason_ + ")");
        else
          say(TrackerReason::kTracking, "tracking");
      }
      imu_ = Watch::kFresh;
    }
    last_device_time_us_ = sample.device_time_us;
    last_sample_host_s_ = now_s;
    if (control_active() && settings_.scheme == ControlScheme::kImuOrientation) {
      command_ = orientation_setpoint(settings_.control, settings_.q_sb, activation_, q_ns_);
    }
    if (settings_.scheme == ControlScheme::kImuOrientation)
      apply_command(double(sample.device_time_us) * 1e-6);
  }
  out.q_ns = q_ns_;
  out.phi_rad = phi_;
  out.active = control_active();
  out.frozen = imu_ == Watch::kFrozen;
  return out;
}

void Tracker::apply_command(double t_s) {
  const double dt = std::isnan(last_dynamics_t_s_) ? 0.0 : t_s - last_dynamics_t_s_;
  last_dynamics_t_s_ = t_s;
  JointDynamicsSettings prosthesis = settings_.prosthesis;
  prosthesis.limits = settings_.control.limits;  // one set of joint limits for law and joint
  if (dt > 0.0 && dt <= settings_.max_step_s)
    phi_ = joint_dynamics_step(prosthesis, joints_, command_, dt);
  else if (prosthesis.model == JointDynamicsSettings::Model::kInstantaneous)
    phi_ = clamp_to_limits(command_, prosthesis.limits);
  if (settings_.control.rotation_only) phi_.y() = 0.0;
}

void Tracker::reject_emg(const std::string& why) {
  ++emg_rejected_;
  if (!emg_drives()) return;  // a co-contraction detector simply sees nothing
  emg_ = Watch::kFrozen;
  if (control_active()) {
    control_ = Control::kOff;
    say(TrackerReason::kEmgRejected, why + ": set-point held, control off");
  } else {
    say(TrackerReason::kEmgRejected, why);
  }
}

Tracker::EmgOutput Tracker::on_emg(double t_s, double u1, double u2, double now_s, bool saturated) {
  EmgOutput out;
  if (std::isinf(u1) || std::isinf(u2) || !std::isfinite(t_s)) {
    reject_emg("non-finite sEMG sample rejected");
    out.phi_rad = phi_;
    out.active = control_active();
    return out;
  }
  if (emg_ == Watch::kFrozen && emg_drives() && !control_active())
    say(TrackerReason::kEmgResumed, "sEMG samples resumed; control is off (" + reason_ + ")");
  emg_ = Watch::kFresh;
  last_emg_host_s_ = now_s;
  const double dt = std::isnan(last_emg_t_s_) ? 0.0 : t_s - last_emg_t_s_;
  last_emg_t_s_ = t_s;
  if (procedure_ == Procedure::kEmgAdjustment) step_emg_adjustment(t_s, u1, u2, saturated);
  if (settings_.scheme == ControlScheme::kFourChannelEmg) {
    FourChannelSettings fc = settings_.four_channel;
    if (settings_.control.rotation_only)
      fc.second_mode_enabled = false;  // single-DoF test (§5.5.2)
    const FourChannelOutput f = four_channel_step(fc, four_channel_, t_s, u1, u2);
    out.joint = f.joint;
    out.velocity_rad_s = control_active() ? f.velocity_rad_s : 0.0;
    if (control_active() && dt > 0.0 && dt <= settings_.max_step_s) {
      command_[f.joint] += f.velocity_rad_s * dt;
      command_ = clamp_to_limits(command_, settings_.control.limits);
    }
    apply_command(t_s);
  } else if (settings_.emg_cocontraction_activation &&
             cocontraction_step(settings_.cocontraction, cocontraction_, t_s, u1, u2)) {
    const bool was_active = control_active();
    participant_switch(ParticipantSwitch::kToggle, "co-contraction");
    out.activation_changed = control_active() != was_active;
  }
  out.phi_rad = phi_;
  out.active = control_active();
  return out;
}

void Tracker::set_scheme(ControlScheme scheme) {
  if (scheme == settings_.scheme) return;
  if (control_active()) deactivate("control scheme changed");
  settings_.scheme = scheme;
  command_ = phi_;
  four_channel_ = {};
}

void Tracker::activate(const std::string& why) {
  if (procedure_ != Procedure::kNone) {
    say(TrackerReason::kActivationRefusedProcedure,
        "activation refused (" + why + "): the " + words(procedure_).name + " is running");
    return;
  }
  if (!driving_input_fresh()) {
    const char* what = emg_drives()           ? "sEMG samples are stale or bad"
                       : last_device_time_us_ ? "IMU samples are stale or bad"
                                              : "no IMU samples yet";
    say(TrackerReason::kActivationRefusedInput, "activation refused (" + why + "): " + what);
    return;
  }
  activation_.q_ns_at_activation = q_ns_;
  activation_.phi0_rad = phi_;
  command_ = phi_;
  control_ = Control::kOn;
  say(TrackerReason::kActivated, "control activated by " + why);
}

void Tracker::deactivate(const std::string& why) {
  control_ = Control::kOff;
  say(TrackerReason::kDeactivated, "control deactivated: " + why);
}

bool Tracker::driving_input_fresh() const {
  // Before the first sEMG sample the four-channel control may be switched on: it moves nothing
  // until samples come, and the watchdog arms with the first one.
  if (emg_drives()) return emg_ != Watch::kFrozen;
  return imu_ == Watch::kFresh;
}

bool Tracker::participant_switch(ParticipantSwitch request, const std::string& who) {
  if (clutch_ == Clutch::kOneActivationPerTrial && control_active()) {
    // Off would end the attempt early, and a second "on" would re-reference q(t_a) (eq. 5.17):
    // both are what one activation per attempt rules out.
    ++ignored_switches_;
    say(TrackerReason::kSwitchIgnored, "ignored " + who +
                                           " during the trial: one activation per attempt (§5.5), "
                                           "control stays on");
    return false;
  }
  const bool on = request == ParticipantSwitch::kOn ||
                  (request == ParticipantSwitch::kToggle && !control_active());
  if (on)
    activate(who);
  else if (control_active())
    deactivate((request == ParticipantSwitch::kToggle ? "toggled by " : "requested by ") + who);
  return true;
}

void Tracker::set_trial_running(bool running, ClutchRule rule) {
  if (!running)
    clutch_ = Clutch::kNoTrial;
  else
    clutch_ = rule == ClutchRule::kFree ? Clutch::kFree : Clutch::kOneActivationPerTrial;
}

void Tracker::set_rotation_only(bool rotation_only) {
  settings_.control.rotation_only = rotation_only;
  if (rotation_only) phi_.y() = command_.y() = 0.0;
}

void Tracker::set_setpoint(const Vec2& phi_rad) {
  if (!phi_rad.allFinite()) return;  // a malformed command must not poison the set-point
  phi_ = clamp_to_limits(phi_rad, settings_.control.limits);
  command_ = phi_;
  joints_ = {};
  joints_.angle_rad = phi_;
  // A running activation continues from here with the current orientation as reference.
  activation_.q_ns_at_activation = q_ns_;
  activation_.phi0_rad = phi_;
}

namespace {
std::string silence(const char* what, double age_s, double limit_s) {
  return std::string("no ") + what + " sample for " +
         std::to_string(int(std::lround(age_s * 1e3))) + " ms (limit " +
         std::to_string(int(std::lround(limit_s * 1e3))) + " ms)";
}
}  // namespace

bool Tracker::check_stale(double now_s) {
  bool froze = false;
  if (imu_ == Watch::kFresh && now_s - last_sample_host_s_ > settings_.stale_after_s) {
    imu_ = Watch::kFrozen;
    froze = true;
    const std::string why = silence("IMU", now_s - last_sample_host_s_, settings_.stale_after_s);
    if (control_active() && !emg_drives()) {
      control_ = Control::kOff;
      say(TrackerReason::kImuStale, why + ": set-point frozen, control off");
    } else {
      say(TrackerReason::kImuStale, why);
    }
  }
  if (emg_drives() && emg_ == Watch::kFresh &&
      now_s - last_emg_host_s_ > settings_.emg_stale_after_s) {
    emg_ = Watch::kFrozen;
    froze = true;
    const std::string why = silence("sEMG", now_s - last_emg_host_s_, settings_.emg_stale_after_s);
    if (control_active()) {
      control_ = Control::kOff;
      say(TrackerReason::kEmgStale, why + ": set-point held, control off");
    } else {
      say(TrackerReason::kEmgStale, why);
    }
  }
  return froze;
}

TrackerState Tracker::state() const {
  if (emg_drives() && emg_ == Watch::kFrozen) return TrackerState::kFrozen;
  if (procedure_ == Procedure::kEmgAdjustment) return TrackerState::kAdjustingEmg;  // needs no IMU
  if (!last_device_time_us_) return TrackerState::kWaitingForImu;
  if (imu_ == Watch::kFrozen && !emg_drives()) return TrackerState::kFrozen;  // the IMU drives
  if (procedure_ == Procedure::kAlignment) return TrackerState::kAligning;
  if (procedure_ == Procedure::kCalibration) return TrackerState::kCalibrating;
  return control_active() ? TrackerState::kActive : TrackerState::kTracking;
}

double Tracker::sample_age_s(double now_s) const {
  return last_device_time_us_ ? now_s - last_sample_host_s_ : INFINITY;
}

}  // namespace forearm

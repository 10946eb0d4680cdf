#include "tracker/tracker.hpp"

#include "calibration/calibration_file.hpp"
#include "orientation/four_channel_config.hpp"

#include <cmath>
#include <cstdio>

namespace forearm {

Tracker::Tracker(TrackerSettings settings) : settings_(std::move(settings)) {
  settings_.q_sb.normalize();
  set_calibration(settings_.calibration, settings_.calibration_id);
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

void Tracker::step_calibration(const ImuSample& raw) {
  const CaptureEvent e = calibration_capture_step(settings_.calibration_capture, capture_, raw);
  if (e == CaptureEvent::kSolved) {
    ImuCalibration c = capture_.result.calibration();
    c.source = "forearm-track live capture (" + std::to_string(c.poses) + " poses)";
    calibrating_ = false;
    calibration_finished_ = true;
    const std::string id = forearm::calibration_id(c);
    set_calibration(std::move(c), id);
    reason_ = "calibration solved from " + std::to_string(capture_.result.accel.poses) +
              " poses and in effect";
  } else if (e == CaptureEvent::kFailed) {
    calibrating_ = false;
    calibration_finished_ = true;
    reason_ = "calibration refused: " + capture_.note;
  } else if (e != CaptureEvent::kNone) {
    reason_ = "calibration: " + std::to_string(capture_.poses.size()) + " of " +
              std::to_string(capture_.target) + " poses" +
              (capture_.note.empty() ? "" : "; " + capture_.note);
  }
}

void Tracker::start_calibration() {
  if (active_) deactivate("calibration started");
  cancel_alignment("calibration started");
  calibration_capture_start(settings_.calibration_capture, capture_);
  calibrating_ = true;
  calibration_finished_ = false;
  reason_ = "calibration started";
}

void Tracker::cancel_calibration(const std::string& why) {
  if (!calibrating_) return;
  calibrating_ = false;
  capture_.samples = {};  // release the recording
  reason_ = "calibration cancelled: " + why;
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
  if (is_finite(raw) && calibrating_) step_calibration(raw);  // the capture needs raw readings
  const ImuSample sample =
      settings_.calibration && is_finite(raw)
          ? apply_calibration_except_gyro_temperature(*settings_.calibration, raw)
          : raw;
  const std::string implausible = is_finite(sample) ? implausibility(sample) : "non-finite";
  if (!implausible.empty()) {
    ++rejected_;
    if (active_ && !emg_drives())
      deactivate(implausible + " IMU sample: set-point frozen, control off");
    frozen_ = true;
    reason_ = implausible + " IMU sample rejected (seq " + std::to_string(seq) + ")";
  } else {
    const double dt = double(sample.device_time_us - last_device_time_us_) * 1e-6;
    if (have_sample_ && dt > 0.0 && dt <= settings_.max_step_s) {
      q_ns_ = orientation_step(settings_.integrator, settings_.estimation, estimator_, sample, dt);
      rate_hz_ = rate_hz_ == 0.0 ? 1.0 / dt : 0.99 * rate_hz_ + 0.01 / dt;
      out.integrated = true;
    } else if (have_sample_) {
      // A jump in device time (device restart, long gap) cannot be integrated honestly.
      if (active_ && !emg_drives())
        deactivate("IMU device time jumped by " + std::to_string(dt) + " s: control off");
      reason_ = "IMU device time jumped by " + std::to_string(dt) + " s";
    }
    if (aligning_ && out.integrated) {
      const AlignmentEvent e =
          alignment_step(settings_.alignment, alignment_, sample.gyro_rad_s, sample.accel_m_s2, dt);
      if (e == AlignmentEvent::kAccepted) {
        settings_.q_sb = alignment_.result.q_sb;
        aligning_ = false;
        alignment_finished_ = true;
        reason_ = "alignment accepted (axes " +
                  std::to_string(int(std::lround(alignment_.result.axis_angle_deg))) +
                  " deg apart)";
      } else if (e == AlignmentEvent::kRefused) {
        aligning_ = false;
        alignment_finished_ = true;
        reason_ = "alignment refused: " + alignment_.result.reason;
      } else {
        reason_ = alignment_guidance(alignment_);
      }
    }
    if (!out.integrated)
      q_ns_ = orientation_restart(settings_.integrator, settings_.estimation, estimator_, sample);
    if (!have_sample_ || frozen_) {
      // Keep the cause: the next sample comes within milliseconds, before any status is sent.
      if (!active_)
        reason_ = frozen_ ? "IMU samples resumed; control is off (" + reason_ + ")" : "tracking";
      frozen_ = false;
    }
    have_sample_ = true;
    last_device_time_us_ = sample.device_time_us;
    last_sample_host_s_ = now_s;
    if (active_ && settings_.scheme == ControlScheme::kImuOrientation) {
      command_ = orientation_setpoint(settings_.control, settings_.q_sb, activation_, q_ns_);
    }
    if (settings_.scheme == ControlScheme::kImuOrientation)
      apply_command(double(sample.device_time_us) * 1e-6);
  }
  out.q_ns = q_ns_;
  out.phi_rad = phi_;
  out.active = active_;
  out.frozen = frozen_;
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
  emg_frozen_ = true;
  if (active_) {
    active_ = false;
    reason_ = why + ": set-point held, control off";
  } else {
    reason_ = why;
  }
}

void Tracker::start_emg_adjustment() {
  if (active_) deactivate("sEMG adjustment started");
  four_channel_adjustment_start(adjustment_);
  settings_.emg_adjustment.base = settings_.four_channel;  // v_max and the second mode stay
  adjusting_emg_ = true;
  adjustment_finished_ = false;
  reason_ = four_channel_adjustment_guidance(settings_.emg_adjustment, adjustment_);
}

void Tracker::cancel_emg_adjustment(const std::string& why) {
  if (!adjusting_emg_) return;
  adjusting_emg_ = false;
  four_channel_adjustment_start(adjustment_);  // release the recording
  reason_ = "sEMG adjustment cancelled: " + why;
}

bool Tracker::accept_emg_adjustment(const FourChannelSettings& s) {
  if (!adjusting_emg_ || adjustment_.step != AdjustmentStep::kProposed) {
    reason_ = "sEMG adjustment: no proposal to accept";
    return false;
  }
  try {
    validate_adjustment(s);
  } catch (const std::invalid_argument& e) {
    reason_ =
        std::string("sEMG adjustment not accepted: ") + e.what() + "; the proposal still waits";
    return false;
  }
  settings_.four_channel = s;
  four_channel_ = {};
  adjusting_emg_ = false;
  for (auto& r : adjustment_.recorded) r = {};
  char text[160];
  std::snprintf(text, sizeof text,
                "sEMG adjustment accepted: U_on %.3f V, U_high %.3f V, t_s %.2f s in effect",
                s.u_on_v, s.u_high_v, s.t_s);
  reason_ = text;
  return true;
}

bool Tracker::accept_emg_adjustment_changes(const std::string& changes, const std::string& who) {
  if (!adjusting_emg_ || adjustment_.step != AdjustmentStep::kProposed)
    return accept_emg_adjustment(adjustment_.result.proposal);  // refused: nothing to accept
  FourChannelSettings s;
  try {
    s = apply_adjustment_changes(changes, "EMG_ADJUST_ACCEPT from " + who,
                                 adjustment_.result.proposal);
  } catch (const std::runtime_error& e) {
    reason_ =
        std::string("sEMG adjustment not accepted: ") + e.what() + "; the proposal still waits";
    return false;
  }
  return accept_emg_adjustment(s);
}

void Tracker::step_emg_adjustment(double t_s, double u1, double u2, bool saturated) {
  const int contractions = adjustment_.contractions;
  const AdjustmentEvent e =
      four_channel_adjustment_step(settings_.emg_adjustment, adjustment_, t_s, u1, u2, saturated);
  // A counted contraction is no event of the procedure, but the guidance's "(n of 3)" moves on.
  if (e == AdjustmentEvent::kNone) {
    if (adjustment_.contractions != contractions)
      reason_ = four_channel_adjustment_guidance(settings_.emg_adjustment, adjustment_);
    return;
  }
  adjustment_finished_ = e == AdjustmentEvent::kProposed || e == AdjustmentEvent::kRefused;
  if (e == AdjustmentEvent::kRefused) adjusting_emg_ = false;  // control may come back
  reason_ = four_channel_adjustment_guidance(settings_.emg_adjustment, adjustment_);
}

Tracker::EmgOutput Tracker::on_emg(double t_s, double u1, double u2, double now_s, bool saturated) {
  EmgOutput out;
  if (std::isinf(u1) || std::isinf(u2) || !std::isfinite(t_s)) {
    reject_emg("non-finite sEMG sample rejected");
    out.phi_rad = phi_;
    out.active = active_;
    return out;
  }
  if (emg_frozen_ && emg_drives() && !active_)
    reason_ = "sEMG samples resumed; control is off (" + reason_ + ")";
  emg_frozen_ = false;
  have_emg_ = true;
  last_emg_host_s_ = now_s;
  const double dt = std::isnan(last_emg_t_s_) ? 0.0 : t_s - last_emg_t_s_;
  last_emg_t_s_ = t_s;
  if (adjusting_emg_) step_emg_adjustment(t_s, u1, u2, saturated);
  if (settings_.scheme == ControlScheme::kFourChannelEmg) {
    FourChannelSettings fc = settings_.four_channel;
    if (settings_.control.rotation_only)
      fc.second_mode_enabled = false;  // single-DoF test (§5.5.2)
    const FourChannelOutput f = four_channel_step(fc, four_channel_, t_s, u1, u2);
    out.joint = f.joint;
    out.velocity_rad_s = active_ ? f.velocity_rad_s : 0.0;
    if (active_ && dt > 0.0 && dt <= settings_.max_step_s) {
      command_[f.joint] += f.velocity_rad_s * dt;
      command_ = clamp_to_limits(command_, settings_.control.limits);
    }
    apply_command(t_s);
  } else if (settings_.emg_cocontraction_activation &&
             cocontraction_step(settings_.cocontraction, cocontraction_, t_s, u1, u2)) {
    const bool was_active = active_;
    participant_switch(ParticipantSwitch::kToggle, "co-contraction");
    out.activation_changed = active_ != was_active;
  }
  out.phi_rad = phi_;
  out.active = active_;
  return out;
}

void Tracker::start_alignment() {
  if (active_) deactivate("alignment started");
  cancel_calibration("alignment started");
  alignment_ = {};
  aligning_ = true;
  alignment_finished_ = false;
  reason_ = alignment_guidance(alignment_);
}

void Tracker::cancel_alignment(const std::string& why) {
  if (!aligning_) return;
  aligning_ = false;
  reason_ = "alignment cancelled: " + why;
}

void Tracker::set_scheme(ControlScheme scheme) {
  if (scheme == settings_.scheme) return;
  if (active_) deactivate("control scheme changed");
  settings_.scheme = scheme;
  command_ = phi_;
  four_channel_ = {};
}

void Tracker::activate(const std::string& why) {
  if (aligning_ || calibrating_ || adjusting_emg_) {
    reason_ = "activation refused (" + why + "): the " +
              (aligning_      ? "alignment"
               : calibrating_ ? "calibration"
                              : "sEMG adjustment") +
              " is running";
    return;
  }
  if (!driving_input_fresh()) {
    const char* what = emg_drives()   ? "sEMG samples are stale or bad"
                       : have_sample_ ? "IMU samples are stale or bad"
                                      : "no IMU samples yet";
    reason_ = "activation refused (" + why + "): " + what;
    return;
  }
  activation_.q_ns_at_activation = q_ns_;
  activation_.phi0_rad = phi_;
  command_ = phi_;
  active_ = true;
  reason_ = "control activated by " + why;
}

void Tracker::deactivate(const std::string& why) {
  active_ = false;
  reason_ = "control deactivated: " + why;
}

bool Tracker::driving_input_fresh() const {
  // Before the first sEMG sample the four-channel control may be switched on: it moves nothing
  // until samples come, and the watchdog arms with the first one.
  if (emg_drives()) return !emg_frozen_;
  return have_sample_ && !frozen_;
}

bool Tracker::participant_switch(ParticipantSwitch request, const std::string& who) {
  if (trial_running_ && clutch_ == ClutchRule::kOneActivationPerTrial && active_) {
    // Off would end the attempt early, and a second "on" would re-reference q(t_a) (eq. 5.17):
    // both are what one activation per attempt rules out.
    ++ignored_switches_;
    reason_ =
        "ignored " + who + " during the trial: one activation per attempt (§5.5), control stays on";
    return false;
  }
  const bool on =
      request == ParticipantSwitch::kOn || (request == ParticipantSwitch::kToggle && !active_);
  if (on)
    activate(who);
  else if (active_)
    deactivate((request == ParticipantSwitch::kToggle ? "toggled by " : "requested by ") + who);
  return true;
}

void Tracker::set_trial_running(bool running, ClutchRule rule) {
  trial_running_ = running;
  clutch_ = rule;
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
  if (have_sample_ && !frozen_ && now_s - last_sample_host_s_ > settings_.stale_after_s) {
    frozen_ = true;
    froze = true;
    const std::string why = silence("IMU", now_s - last_sample_host_s_, settings_.stale_after_s);
    if (active_ && !emg_drives()) {
      active_ = false;
      reason_ = why + ": set-point frozen, control off";
    } else {
      reason_ = why;
    }
  }
  if (emg_drives() && have_emg_ && !emg_frozen_ &&
      now_s - last_emg_host_s_ > settings_.emg_stale_after_s) {
    emg_frozen_ = true;
    froze = true;
    const std::string why = silence("sEMG", now_s - last_emg_host_s_, settings_.emg_stale_after_s);
    if (active_) {
      active_ = false;
      reason_ = why + ": set-point held, control off";
    } else {
      reason_ = why;
    }
  }
  return froze;
}

TrackerState Tracker::state() const {
  if (emg_drives() && emg_frozen_) return TrackerState::kFrozen;
  if (adjusting_emg_) return TrackerState::kAdjustingEmg;  // needs no IMU
  if (!have_sample_) return TrackerState::kWaitingForImu;
  if (frozen_ && !emg_drives()) return TrackerState::kFrozen;  // the IMU drives the control
  if (aligning_) return TrackerState::kAligning;
  if (calibrating_) return TrackerState::kCalibrating;
  return active_ ? TrackerState::kActive : TrackerState::kTracking;
}

double Tracker::sample_age_s(double now_s) const {
  return have_sample_ ? now_s - last_sample_host_s_ : INFINITY;
}

}  // namespace forearm

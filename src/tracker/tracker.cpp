#include "tracker/tracker.hpp"

#include <cmath>

namespace forearm {

Tracker::Tracker(TrackerSettings settings) : settings_(std::move(settings)) {
  settings_.q_sb.normalize();
}

TrackerOutput Tracker::on_imu(const ImuSample& sample, int64_t seq, double now_s) {
  record_sequence(sequence_, seq);
  TrackerOutput out;
  if (!is_finite(sample)) {
    ++rejected_;
    if (active_) deactivate("non-finite IMU sample: set-point frozen, control off");
    frozen_ = true;
    reason_ = "non-finite IMU sample rejected (seq " + std::to_string(seq) + ")";
  } else {
    const double dt = double(sample.device_time_us - last_device_time_us_) * 1e-6;
    if (have_sample_ && dt > 0.0 && dt <= settings_.max_step_s) {
      q_ns_ = orientation_step(settings_.integrator, settings_.estimation, estimator_, sample, dt);
      rate_hz_ = rate_hz_ == 0.0 ? 1.0 / dt : 0.99 * rate_hz_ + 0.01 / dt;
      out.integrated = true;
    } else if (have_sample_) {
      // A jump in device time (device restart, long gap) cannot be integrated honestly.
      if (active_) deactivate("IMU device time jumped by " + std::to_string(dt) + " s: control off");
      reason_ = "IMU device time jumped by " + std::to_string(dt) + " s";
    }
    if (!out.integrated) q_ns_ = orientation_restart(settings_.integrator, settings_.estimation, estimator_, sample);
    if (!have_sample_ || frozen_) {
      if (!active_) reason_ = frozen_ ? "IMU samples resumed; control is off" : "tracking";
      frozen_ = false;
    }
    have_sample_ = true;
    last_device_time_us_ = sample.device_time_us;
    last_sample_host_s_ = now_s;
    if (active_) phi_ = orientation_setpoint(settings_.control, settings_.q_sb, activation_, q_ns_);
  }
  out.q_ns = q_ns_;
  out.phi_rad = phi_;
  out.active = active_;
  out.frozen = frozen_;
  return out;
}

void Tracker::activate(const std::string& why) {
  if (!have_sample_ || frozen_) {
    reason_ = "activation refused (" + why + "): " +
              (have_sample_ ? "IMU samples are stale or bad" : "no IMU samples yet");
    return;
  }
  activation_.q_ns_at_activation = q_ns_;
  activation_.phi0_rad = phi_;
  active_ = true;
  reason_ = "control activated by " + why;
}

void Tracker::deactivate(const std::string& why) {
  active_ = false;
  reason_ = "control deactivated: " + why;
}

void Tracker::set_rotation_only(bool rotation_only) {
  settings_.control.rotation_only = rotation_only;
  if (rotation_only) phi_.y() = 0.0;
}

void Tracker::reset_setpoint() {
  phi_.setZero();
  // A running activation continues from neutral with the current orientation as reference.
  activation_.q_ns_at_activation = q_ns_;
  activation_.phi0_rad = phi_;
}

bool Tracker::check_stale(double now_s) {
  if (!have_sample_ || frozen_) return false;
  if (now_s - last_sample_host_s_ <= settings_.stale_after_s) return false;
  frozen_ = true;
  const std::string why = "no IMU sample for " +
                          std::to_string(int(std::lround((now_s - last_sample_host_s_) * 1e3))) +
                          " ms (limit " + std::to_string(int(std::lround(settings_.stale_after_s * 1e3))) + " ms)";
  if (active_) {
    active_ = false;
    reason_ = why + ": set-point frozen, control off";
  } else {
    reason_ = why;
  }
  return true;
}

TrackerState Tracker::state() const {
  if (!have_sample_) return TrackerState::kWaitingForImu;
  if (frozen_) return TrackerState::kFrozen;
  return active_ ? TrackerState::kActive : TrackerState::kTracking;
}

double Tracker::sample_age_s(double now_s) const {
  return have_sample_ ? now_s - last_sample_host_s_ : INFINITY;
}

}  // namespace forearm

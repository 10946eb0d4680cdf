#include "calibration/calibration_capture.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace forearm {

namespace {

std::vector<Vec3> ups(const std::vector<CapturedPose>& poses) {
  std::vector<Vec3> u;
  for (const auto& p : poses) u.push_back(p.up_s);
  return u;
}

CaptureEvent fail(CalibrationCaptureState& st, const std::string& why) {
  st.finished = true;
  st.note = why;
  return CaptureEvent::kFailed;
}

CaptureEvent on_pose(const CalibrationCaptureSettings& s, CalibrationCaptureState& st,
                     const StaticInterval& iv) {
  const Vec3 up = iv.mean_accel_m_s2.normalized();
  double closest = 180.0;
  for (const auto& p : st.poses) {
    closest = std::min(closest, rad_to_deg(std::acos(std::clamp(up.dot(p.up_s), -1.0, 1.0))));
  }
  std::ostringstream o;
  if (closest < s.min_separation_deg) {
    ++st.rejected;
    o << "pose rejected: only " << std::lround(closest) << " deg from one already captured (need "
      << std::lround(s.min_separation_deg) << ")";
    st.note = o.str();
    return CaptureEvent::kPoseRejected;
  }
  st.poses.push_back({up, iv.start_s, iv.duration_s()});
  // Suggestions only matter from the second pose on; the accelerometer check gives them for any
  // count (unit vectors: the scale of the means does not matter for the directions).
  st.check = check_accel_poses(ups(st.poses), s.solve.accel);
  st.note.clear();
  if (static_cast<int>(st.poses.size()) < st.target || !st.check.ok)
    return CaptureEvent::kPoseAccepted;

  try {
    st.result = calibrate_imu(st.samples, s.solve);
    st.solved = true;
    st.finished = true;
    return CaptureEvent::kSolved;
  } catch (const CalibrationError& e) {
    if (static_cast<int>(st.poses.size()) >= s.max_poses) {
      return fail(
          st, "calibration failed with " + std::to_string(st.poses.size()) + " poses: " + e.what());
    }
    st.target = std::min(s.max_poses, static_cast<int>(st.poses.size()) + s.extra_poses_on_failure);
    st.note = std::string("not solvable yet (") + e.what() + ")";
    return CaptureEvent::kPoseAccepted;
  }
}

}  // namespace

void calibration_capture_start(const CalibrationCaptureSettings& s, CalibrationCaptureState& st) {
  st = {};
  st.target = std::max(9, s.target_poses);
  st.check = check_accel_poses({}, s.solve.accel);
}

CaptureEvent calibration_capture_step(const CalibrationCaptureSettings& s,
                                      CalibrationCaptureState& st, const ImuSample& raw) {
  if (st.finished) return CaptureEvent::kNone;
  st.samples.push_back(raw);
  const double span_s =
      (st.samples.back().device_time_us - st.samples.front().device_time_us) * 1e-6;
  if (span_s > s.max_duration_s) {
    std::ostringstream o;
    o << "calibration abandoned after " << std::lround(s.max_duration_s) << " s with "
      << st.poses.size() << " of " << st.target << " poses";
    return fail(st, o.str());
  }
  if (!st.detector) {
    // The detector's window is in samples: measure the rate from the device clock first.
    if (static_cast<int>(st.samples.size()) < s.rate_samples) return CaptureEvent::kNone;
    try {
      st.rate_hz = rate_from_samples(st.samples);
    } catch (const CalibrationError& e) {
      return fail(st, e.what());
    }
    st.detector.emplace(s.detector, st.rate_hz);
  }
  CaptureEvent event = CaptureEvent::kNone;
  while (st.fed < static_cast<int64_t>(st.samples.size()) && !st.finished) {
    if (!st.reference_fixed && st.detector->reference().valid()) {
      // The reference is known now: judge the recording again from its start with it, so the
      // poses held while it was being learnt (the first one, typically) count too.
      const StaticReference reference = st.detector->reference();
      st.detector.emplace(s.detector, st.rate_hz, reference);
      st.reference_fixed = true;
      st.fed = 0;
    }
    if (auto iv = st.detector->push(st.samples[st.fed++])) {
      const CaptureEvent e = on_pose(s, st, *iv);
      if (e != CaptureEvent::kNone) event = e;
    }
  }
  return event;
}

std::string calibration_capture_guidance(const CalibrationCaptureSettings& s,
                                         const CalibrationCaptureState& st) {
  std::ostringstream o;
  if (st.finished) {
    if (st.solved) {
      o << "calibration done: " << st.result.accel.poses << " poses, held-out |a0|-g error ";
      o.precision(2);
      o << st.result.held_out.accel_mae_after_m_s2 / s.solve.g << " g";
    } else {
      o << st.note;
    }
    return o.str();
  }
  if (!st.detector || !st.detector->reference().valid()) {
    o << "hold the sensor still in a first pose, then turn it to new poses and hold each still for "
         "2 s";
  } else if (st.detector->is_static() && st.detector->current_run_s() > 0.2) {
    o << "holding... keep still";
  } else if (!st.check.suggested_names.empty()) {
    o << "turn the sensor so that " << st.check.suggested_names.front()
      << " points up, hold still for 2 s";
  } else {
    o << "turn the sensor to a new pose and hold still for 2 s";
  }
  o << "; " << std::lround(100 * st.check.coverage) << "% of directions covered";
  if (!st.note.empty()) o << " (" << st.note << ")";
  return o.str();
}

Vec3 calibration_capture_next_up(const CalibrationCaptureState& st) {
  if (st.finished || st.check.suggested_up.empty()) return Vec3::Zero();
  return st.check.suggested_up.front();
}

}  // namespace forearm

#include "calibration/calibrate_imu.hpp"
#include "common/statistics.hpp"

#include "calibration/calibration_file.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

namespace forearm {

namespace {

void say(const CalibrationSettings& s, const std::string& line) {
  if (s.progress) s.progress(line);
}

std::vector<Vec3> pose_means(const std::vector<StaticInterval>& intervals) {
  std::vector<Vec3> m;
  m.reserve(intervals.size());
  for (const auto& iv : intervals) m.push_back(iv.mean_accel_m_s2);
  return m;
}

double rms(const std::vector<double>& v) {
  if (v.empty()) return NAN;
  double s = 0;
  for (double x : v) s += x * x;
  return std::sqrt(s / v.size());
}

std::string fmt(double v, int precision = 3) {
  std::ostringstream o;
  o.precision(precision);
  o << v;
  return o.str();
}

// Threshold selection (C1): the static intervals for each rate threshold, and the one whose
// accelerometer fit leaves the smallest residual variance per degree of freedom.
void select_threshold(const std::vector<ImuSample>& samples, const CalibrationSettings& s,
                      const AccelCalibrationSettings& as, CalibrationResult& res) {
  const auto no_rests = [&] {
    std::ostringstream o;
    o << "no static intervals found: no still period of at least " << s.detector.min_interval_s
      << " s in " << fmt(samples.size() / res.rate_hz)
      << " s of data (hold each pose still for 2-4 s)";
    return CalibrationError(o.str());
  };
  // No window with a steady gravity direction: nothing was held still.
  const StaticReference reference = estimate_static_reference(samples, s.detector, res.rate_hz);
  if (!reference.valid()) throw no_rests();
  double best = INFINITY;
  int most_intervals = -1;
  std::string most_why;  // why the detection with the most intervals gave no fit
  for (double fraction : s.rate_fractions) {
    StaticDetectorSettings ds = s.detector;
    ds.rate_fraction = fraction;
    StaticDetection d = detect_static_intervals(samples, ds, res.rate_hz, reference);
    ThresholdTrial t;
    t.rate_fraction = fraction;
    t.rate_threshold_rad_s = d.rate_threshold_rad_s;
    t.intervals = static_cast<int>(d.intervals.size());
    const PoseSetCheck check = check_accel_poses(pose_means(d.intervals), as);
    if (!check.ok) {
      t.why_not = check.message;
    } else {
      try {
        const AccelCalibration a = calibrate_accel(pose_means(d.intervals), as);
        // With exactly 9 poses the fit is exact and says nothing about the threshold: rank it
        // last but keep it usable.
        t.residual_var_per_dof =
            std::isfinite(a.residual_var_per_dof) ? a.residual_var_per_dof : 1e300;
      } catch (const CalibrationError& e) {
        t.why_not = e.what();
      }
    }
    if (t.intervals > most_intervals) {
      most_intervals = t.intervals;
      most_why = t.why_not;
    }
    if (std::isfinite(t.residual_var_per_dof) && t.residual_var_per_dof < best) {  // (C1)
      best = t.residual_var_per_dof;
      res.detection = std::move(d);
    }
    say(s, "rate threshold " + fmt(rad_to_deg(t.rate_threshold_rad_s)) + " deg/s (" +
               fmt(fraction) + " x the moves' " + fmt(rad_to_deg(reference.move_rate_rad_s)) +
               "): " + std::to_string(t.intervals) + " static intervals" +
               (t.why_not.empty() ? ", accelerometer residual " +
                                        fmt(std::sqrt(t.residual_var_per_dof)) + " m/s^2"
                                  : ""));
    res.trials.push_back(t);
  }
  if (!std::isfinite(best)) {
    if (most_intervals <= 0) throw no_rests();
    throw CalibrationError(most_why);
  }
  say(s, "using rate threshold " + fmt(rad_to_deg(res.detection.rate_threshold_rad_s)) +
             " deg/s: " + std::to_string(res.detection.intervals.size()) + " static poses");
}

// Final fits on all poses of the chosen intervals (C2), timed together; returns the rotations
// the gyro fit used (none without gyro_fit), which the held-out evaluation splits.
std::vector<GyroTransition> final_fits(const std::vector<ImuSample>& samples,
                                       const CalibrationSettings& s,
                                       const AccelCalibrationSettings& as,
                                       const std::vector<Vec3>& means, CalibrationResult& res) {
  const auto& intervals = res.detection.intervals;
  const auto t0 = std::chrono::steady_clock::now();
  res.accel = calibrate_accel(means, as);
  res.gyro_bias_rad_s = gyro_bias_from_static(intervals, &res.gyro_bias_sigma_rad_s);
  std::vector<GyroTransition> transitions;
  if (s.gyro_fit) {
    transitions = gyro_transitions(samples, intervals, res.accel.model, s.gyro,
                                   &res.gyro_skipped_transitions);
    res.gyro = calibrate_gyro(transitions, res.gyro_bias_rad_s, s.gyro);
    res.gyro_fitted = true;
  } else {
    res.gyro.model.bias = res.gyro_bias_rad_s;
  }
  res.gyro.bias_sigma_rad_s = res.gyro_bias_sigma_rad_s;
  res.gyro.bias_intervals = static_cast<int>(intervals.size());
  res.gyro.skipped_transitions = res.gyro_skipped_transitions;
  res.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  say(s, "accelerometer: " + std::to_string(res.accel.poses) + " poses, residual RMS " +
             fmt(res.accel.residual_rms_m_s2) +
             " m/s^2; gyro: " + std::to_string(res.gyro.transitions) +
             " rotations, direction RMS " + fmt(rad_to_deg(res.gyro.residual_rms_rad)) +
             " deg; solved in " + fmt(res.solve_time_s) + " s");
  return transitions;
}

// Held-out accelerometer evaluation (C3) over h.folds folds: each pose's ‖a0‖ − g by a fit to
// the poses of the other folds.
void held_out_accel(const CalibrationSettings& s, const AccelCalibrationSettings& as,
                    const std::vector<Vec3>& means, HeldOutEvaluation& h) {
  const int n = static_cast<int>(means.size());
  double before = 0, after = 0;
  h.accel_errors_after_m_s2.assign(n, NAN);
  for (int f = 0; f < h.folds; ++f) {
    std::vector<Vec3> train, test;
    std::vector<int> test_index;
    for (int i = 0; i < n; ++i) {
      if (i % h.folds == f) {
        test.push_back(means[i]);
        test_index.push_back(i);
      } else {
        train.push_back(means[i]);
      }
    }
    AccelCalibration a;
    try {
      a = calibrate_accel(train, as);
    } catch (const CalibrationError& e) {
      h.note = std::string("a fold could not be fitted: ") + e.what();
      continue;
    }
    for (size_t j = 0; j < test.size(); ++j) {
      const double e = correct(a.model, test[j]).norm() - s.g;
      h.accel_errors_after_m_s2[test_index[j]] = e;
      after += std::fabs(e);
      before += std::fabs(test[j].norm() - s.g);
      ++h.test_poses;
    }
  }
  if (h.test_poses > 0) {
    h.accel_mae_before_m_s2 = before / h.test_poses;  // (C3)
    h.accel_mae_after_m_s2 = after / h.test_poses;    // (C3)
  }
}

// Held-out gyro evaluation (C4): the gravity-direction error of each rotation by a fit to the
// rotations of the other folds, against no correction and the bias alone.
void held_out_gyro(const CalibrationSettings& s, const std::vector<GyroTransition>& transitions,
                   const Vec3& gyro_bias_rad_s, HeldOutEvaluation& h) {
  const int m = static_cast<int>(transitions.size());
  const int folds = std::min(h.folds, m / 4);  // keep ≥ 3/4 of the rotations in each fit
  std::vector<double> raw, bias_only, fitted;
  TriadErrorModel ident;
  TriadErrorModel bias_model;
  bias_model.bias = gyro_bias_rad_s;
  for (int f = 0; f < folds; ++f) {
    std::vector<GyroTransition> train, test;
    for (int i = 0; i < m; ++i) (i % folds == f ? test : train).push_back(transitions[i]);
    GyroCalibration g;
    try {
      g = calibrate_gyro(train, gyro_bias_rad_s, s.gyro);
    } catch (const CalibrationError& e) {
      h.note = std::string("a gyro fold could not be fitted: ") + e.what();
      continue;
    }
    for (double e : gyro_angle_errors(test, g.model)) fitted.push_back(e);
    for (double e : gyro_angle_errors(test, bias_model)) bias_only.push_back(e);
    for (double e : gyro_angle_errors(test, ident)) raw.push_back(e);
  }
  h.test_transitions = static_cast<int>(fitted.size());
  h.gyro_rms_raw_rad = rms(raw);
  h.gyro_rms_bias_only_rad = rms(bias_only);
  h.gyro_rms_after_rad = rms(fitted);
  if (folds < 2 && h.note.empty()) h.note = "too few rotations for a held-out gyro evaluation";
}

// Held-out evaluation (C3, C4): folds as small as it takes to leave ≥ 9 calibration poses
// (leave-one-out for 10 poses).
void held_out_evaluation(const CalibrationSettings& s, const AccelCalibrationSettings& as,
                         const std::vector<Vec3>& means,
                         const std::vector<GyroTransition>& transitions, CalibrationResult& res) {
  HeldOutEvaluation& h = res.held_out;
  const int n = static_cast<int>(means.size());
  if (!(s.max_folds > 0 && n >= 10)) {
    h.note = "held-out evaluation needs at least 10 poses (9 to fit, 1 to test)";
    return;
  }
  const int fold_size = std::max(1, std::min((n + s.max_folds - 1) / s.max_folds, n - 9));
  h.folds = (n + fold_size - 1) / fold_size;
  held_out_accel(s, as, means, h);
  if (res.gyro_fitted) held_out_gyro(s, transitions, res.gyro_bias_rad_s, h);
  say(s, "held out (" + std::to_string(h.folds) + " folds): |a0|-g MAE " +
             fmt(h.accel_mae_before_m_s2 / s.g) + " g before, " +
             fmt(h.accel_mae_after_m_s2 / s.g) + " g after; gyro direction RMS " +
             fmt(rad_to_deg(h.gyro_rms_bias_only_rad)) + " deg (bias only), " +
             fmt(rad_to_deg(h.gyro_rms_after_rad)) + " deg after");
}

}  // namespace

double rate_from_samples(const std::vector<ImuSample>& samples) {
  if (samples.size() < 2) throw CalibrationError("fewer than 2 samples: nothing to calibrate");
  std::vector<double> dt;
  for (size_t i = 1; i < samples.size(); i += std::max<size_t>(1, samples.size() / 5000)) {
    dt.push_back((samples[i].device_time_us - samples[i - 1].device_time_us) * 1e-6);
  }
  const double med = median(dt);
  if (!(med > 0))
    throw CalibrationError("the timestamps do not increase: cannot tell the sample rate");
  return 1.0 / med;
}

ImuCalibration CalibrationResult::calibration() const {
  ImuCalibration c;
  c.g_m_s2 = accel.g;
  c.accel = accel.model;
  c.gyro = gyro.model;
  c.poses = accel.poses;
  c.transitions = gyro.transitions;
  c.accel_misalignment_sigma_rad = accel.misalignment_sigma_rad;
  c.accel_scale_sigma = accel.scale_sigma;
  c.accel_bias_sigma_m_s2 = accel.bias_sigma_m_s2;
  c.gyro_misalignment_sigma_rad = gyro.misalignment_sigma_rad;
  c.gyro_scale_sigma = gyro.scale_sigma;
  c.gyro_bias_sigma_rad_s = gyro_bias_sigma_rad_s;
  c.accel_mae_before_m_s2 = held_out.accel_mae_before_m_s2;
  c.accel_mae_after_m_s2 = held_out.accel_mae_after_m_s2;
  c.gyro_rms_before_rad = held_out.gyro_rms_bias_only_rad;
  c.gyro_rms_after_rad = held_out.gyro_rms_after_rad;
  // Literally as a file holds it: the file keeps some figures in degrees, and some doubles do
  // not survive rad → deg → rad to the last bit, which would give the calibration in memory
  // another calibration_id than the same calibration loaded from its file. (One pass through the
  // file's form is stable.) A result the file reader refuses is returned as it is.
  try {
    return calibration_from_json(calibration_to_json(c), "calibration result");
  } catch (const std::exception&) {
    return c;
  }
}

CalibrationResult calibrate_imu(const std::vector<ImuSample>& samples,
                                const CalibrationSettings& s) {
  CalibrationResult res;
  res.samples = static_cast<int64_t>(samples.size());
  for (size_t i = 0; i < samples.size(); ++i) {
    if (!is_finite(samples[i])) {
      throw CalibrationError("sample " + std::to_string(i + 1) +
                             " (t = " + fmt(samples[i].device_time_us * 1e-6, 9) +
                             " s) has a non-finite reading");
    }
  }
  res.rate_hz = rate_from_samples(samples);
  AccelCalibrationSettings as = s.accel;
  as.g = s.g;
  select_threshold(samples, s, as, res);  // (C1)
  const std::vector<Vec3> means = pose_means(res.detection.intervals);
  const std::vector<GyroTransition> transitions = final_fits(samples, s, as, means, res);  // (C2)
  held_out_evaluation(s, as, means, transitions, res);  // (C3, C4)
  return res;
}

}  // namespace forearm

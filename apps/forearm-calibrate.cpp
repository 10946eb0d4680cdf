// forearm-calibrate: offline accelerometer and gyro calibration from one recording of static
// poses joined by rotations (thesis §5.1, §6.2.1; Tedaldi et al. 2014). Reads an lcm-logger log,
// a CSV (t,ax,ay,az,gx,gy,gz[,temp_c]; s, m/s², rad/s, °C) or an XDF file's IMU stream; writes the calibration file
// (calibration/calibration_file.hpp) and a JSON summary; prints progress and the result.

#include "bus/cli.hpp"
#include "bus/clock.hpp"
#include "bus/imu_log_import.hpp"
#include "calibration/calibration_file.hpp"
#include "calibration/imu_calibration.hpp"
#include "noise/noise_record_files.hpp"
#include "streams/xdf_record.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>

using namespace forearm;
using json = nlohmann::json;

namespace {

struct Options {
  std::string input, out, summary, serial, channel = "IMU", sweep;
  std::string xdf_stream, device_profile;
  double g = kStandardGravity;
  double reference_c = NAN;
  double min_pose_s = 1.0, window_s = 0.4;
  bool no_gyro_fit = false, quiet = false;
};

struct Record {
  std::vector<ImuSample> samples;
  std::string device_id;
  bool has_temperature = false;
};

// Any supported file into samples. Gaps are let through: the calibration skips a rotation that
// contains one, and a pose is a pose either way.
Record read_record(const std::string& path, const Options& o) {
  const std::string& channel = o.channel;
  Record r;
  const RecordFormat format = detect_record_format(path);
  auto sink = [&](const double* rows, int64_t n, int64_t) {
    for (int64_t i = 0; i < n; ++i) {
      const double* row = rows + i * kRecordCols;
      ImuSample s;
      s.device_time_us = static_cast<int64_t>(std::llround(row[kColTime] * 1e6));
      s.counter = static_cast<int64_t>(r.samples.size());
      s.accel_m_s2 = Vec3(row[kColAx], row[kColAy], row[kColAz]);
      s.gyro_rad_s = Vec3(row[kColGx], row[kColGy], row[kColGz]);
      s.temperature_c = row[kColTemp];
      r.samples.push_back(s);
    }
  };
  RecordInfo info;
  if (format == RecordFormat::kCsv) {
    RecordReadSettings rs;
    rs.gap_factor = INFINITY;
    info = probe_csv(path, rs);
    for (int c = kColTime; c <= kColGz; ++c) {
      if (!info.present[c]) {
        throw std::runtime_error(path + ":1: no column '" + record_column_name(c) +
                                 "': calibration needs t,ax,ay,az,gx,gy,gz (s, m/s^2, rad/s)");
      }
    }
    r.samples.reserve(info.rows);
    stream_csv(info, rs, sink);
  } else if (format == RecordFormat::kXdf) {
    RecordReadSettings rs;
    rs.gap_factor = INFINITY;
    rs.reject_gaps = false;
    rs.xdf_stream = o.xdf_stream;
    rs.device_profile = o.device_profile;
    info = probe_xdf_record(path, rs);
    r.samples.reserve(info.rows);
    stream_xdf_record(info, rs, sink);
  } else if (format == RecordFormat::kLcmLog) {
    bus::ImuLogReadSettings ls;
    ls.channel = channel;
    ls.gap_factor = INFINITY;
    ls.allow_gaps = true;
    info = bus::probe_imu_log(path, ls);
    r.samples.reserve(info.rows);
    bus::stream_imu_log(info, ls, sink);
  } else {
    throw std::runtime_error("'" + path +
                             "': raw float64 input has no timestamps to integrate the gyro with; "
                             "use a CSV with a t column, an LCM log or an XDF file");
  }
  r.device_id = info.device_id;
  r.has_temperature = info.present[kColTemp];
  return r;
}

json num(double v) { return json_number(v); }
json vec(const Vec3& v) { return json_vec3(v); }
json rows(const Mat3& m) { return json_rows(m); }

json summary_json(const Options& o, const Record& rec, const CalibrationResult& r,
                  const ImuCalibration& cal) {
  json j;
  j["input"] = o.input;
  j["device_serial"] = cal.device_serial;
  j["g_m_s2"] = o.g;
  j["g_note"] =
      "local gravity used for the fit; a wrong g is absorbed into the accelerometer scale factors";
  j["samples"] = r.samples;
  j["rate_hz"] = r.rate_hz;
  json ivs = json::array();
  for (const auto& iv : r.detection.intervals) {
    ivs.push_back({{"start_s", iv.start_s},
                   {"end_s", iv.end_s},
                   {"samples", iv.samples},
                   {"mean_accel_m_s2", vec(iv.mean_accel_m_s2)},
                   {"mean_gyro_rad_s", vec(iv.mean_gyro_rad_s)},
                   {"stillness", iv.stillness}});
  }
  json trials = json::array();
  for (const auto& t : r.trials) {
    trials.push_back({{"threshold_factor", t.factor},
                      {"intervals", t.intervals},
                      {"accel_residual_var_per_dof_m2_s4",
                       num(t.residual_var_per_dof < 1e299 ? t.residual_var_per_dof : NAN)},
                      {"why_not", t.why_not}});
  }
  j["static_detection"] = {{"window_s", o.window_s},
                           {"min_interval_s", o.min_pose_s},
                           {"noise_floor_accel_var_m2_s4", r.detection.floor.accel_var},
                           {"noise_floor_gyro_var_rad2_s2", r.detection.floor.gyro_var},
                           {"threshold_factor", r.detection.threshold_factor},
                           {"thresholds_tried", trials},
                           {"intervals_found", r.detection.intervals.size()},
                           {"intervals", ivs}};
  const auto& a = r.accel;
  const auto& h = r.held_out;
  j["accel"] = {{"T", rows(a.model.misalignment)},
                {"K", vec(a.model.scale)},
                {"b", vec(a.model.bias)},
                {"b_unit", "m/s^2"},
                {"misalignment_deg",
                 {{"alpha_yz", rad_to_deg(a.misalignment_rad[0])},
                  {"alpha_zy", rad_to_deg(a.misalignment_rad[1])},
                  {"alpha_zx", rad_to_deg(a.misalignment_rad[2])}}},
                {"uncertainty_1sigma",
                 {{"misalignment_deg", vec(a.misalignment_sigma_rad * kDegPerRad)},
                  {"K", vec(a.scale_sigma)},
                  {"b_m_s2", vec(a.bias_sigma_m_s2)}}},
                {"poses", a.poses},
                {"cost_J_m2_s4", a.cost},
                {"residual_rms_m_s2", a.residual_rms_m_s2},
                {"residuals_m_s2", a.residuals_m_s2},
                {"conditioning", a.conditioning},
                {"iterations", a.iterations},
                {"converged", a.converged},
                {"held_out",
                 {{"folds", h.folds},
                  {"test_poses", h.test_poses},
                  {"mae_before_m_s2", num(h.accel_mae_before_m_s2)},
                  {"mae_after_m_s2", num(h.accel_mae_after_m_s2)},
                  {"mae_before_g", num(h.accel_mae_before_m_s2 / o.g)},
                  {"mae_after_g", num(h.accel_mae_after_m_s2 / o.g)},
                  {"definition",
                   "mean over held-out poses of | |a0| - g | of the pose mean (thesis eq. 6.1), "
                   "each fold predicted by a fit to the other poses"},
                  {"note", h.note}}}};
  const auto& g = r.gyro;
  json gm = json::array(), gs = json::array();
  for (int i = 0; i < 6; ++i) {
    gm.push_back(rad_to_deg(g.misalignment_rad[i]));
    gs.push_back(num(rad_to_deg(g.misalignment_sigma_rad[i])));
  }
  j["gyro"] = {{"T", rows(g.model.misalignment)},
               {"K", vec(g.model.scale)},
               {"b", vec(g.model.bias)},
               {"b_unit", "rad/s"},
               {"fitted", r.gyro_fitted},
               {"misalignment_deg", gm},
               {"misalignment_order", "beta_yz, beta_zy, beta_xz, beta_zx, beta_xy, beta_yx"},
               {"uncertainty_1sigma",
                {{"misalignment_deg", gs},
                 {"K", vec(g.scale_sigma)},
                 {"b_rad_s", vec(r.gyro_bias_sigma_rad_s)}}},
               {"bias_intervals", g.bias_intervals},
               {"transitions", g.transitions},
               {"skipped_transitions", r.gyro_skipped_transitions},
               {"cost", g.cost},
               {"residual_rms_deg", rad_to_deg(g.residual_rms_rad)},
               {"conditioning", g.conditioning},
               {"iterations", g.iterations},
               {"converged", g.converged},
               {"held_out",
                {{"test_transitions", h.test_transitions},
                 {"direction_rms_raw_deg", num(rad_to_deg(h.gyro_rms_raw_rad))},
                 {"direction_rms_bias_only_deg", num(rad_to_deg(h.gyro_rms_bias_only_rad))},
                 {"direction_rms_after_deg", num(rad_to_deg(h.gyro_rms_after_rad))},
                 {"definition",
                  "RMS angle between the gravity direction predicted by integrating the rates "
                  "across a rotation and the one measured after it"}}}};
  j["solve_time_s"] = r.solve_time_s;
  j["temperature"] =
      cal.temperature.present ? calibration_to_json(cal)["temperature"] : json(nullptr);
  j["has_temperature"] = rec.has_temperature;
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Accelerometer and gyro calibration from a recording of static poses joined by rotations\n"
      "(thesis §5.1, eq. 5.1-5.3; Tedaldi et al. 2014). Hold the sensor still in 10 or more "
      "(better:\n"
      "~50) orientations for 2-4 s each, turning it about different axes in between.\n"
      "INPUT is an lcm-logger log (imu_sample_t on --channel), a CSV with columns\n"
      "t,ax,ay,az,gx,gy,gz[,temp_c] in s, m/s^2, rad/s, degC, or an XDF file (LabRecorder) with "
      "an\n"
      "IMU stream (--xdf-stream; channels by label gx..az with units, or --device-profile).\n\n"
      "Example:\n"
      "  forearm-calibrate session.lcmlog --g 9.8094 --out calib.json --summary summary.json\n"
      "  forearm-calibrate poses.xdf --xdf-stream name=ArmIMU --out calib.json",
      "forearm-calibrate"};
  Options o;
  app.add_option("INPUT", o.input, "lcm-logger log, CSV or XDF file")->required();
  app.add_option("--g", o.g,
                 "local gravity, m/s^2 (default 9.80665; a wrong g ends up in the scale factors)")
      ->check(CLI::Range(9.0, 10.5));
  app.add_option("--out", o.out, "calibration file to write (JSON)");
  app.add_option("--summary", o.summary, "JSON summary to write");
  app.add_option("--serial", o.serial,
                 "device serial for the file (default: the log's device_id, else 'unknown')");
  app.add_option("--channel", o.channel, "IMU channel in an LCM log")->capture_default_str();
  app.add_option("--temperature-sweep", o.sweep,
                 "static record under a temperature sweep (with temp_c): fits the bias-temperature "
                 "polynomial");
  app.add_option("--reference-temp", o.reference_c,
                 "temperature of the calibration, degC (default: the mean of INPUT's temperature)");
  app.add_option("--min-pose", o.min_pose_s, "shortest still period that counts as a pose, s")
      ->check(CLI::Range(0.2, 60.0))
      ->capture_default_str();
  app.add_option("--window", o.window_s, "variance window of the static detector, s")
      ->check(CLI::Range(0.05, 10.0))
      ->capture_default_str();
  app.add_flag("--no-gyro-fit", o.no_gyro_fit,
               "gyro bias only (the record has no rotations between poses)");
  app.add_flag("--quiet", o.quiet, "no progress on stderr");
  bus::add_xdf_options(app, o.xdf_stream, &o.device_profile);

  return bus::run_main(app, argc, argv, [&] {
    auto progress = [&](const std::string& line) {
      if (!o.quiet) std::fprintf(stderr, "forearm-calibrate: %s\n", line.c_str());
    };
    progress("reading " + o.input);
    const Record rec = read_record(o.input, o);
    progress(std::to_string(rec.samples.size()) + " samples");

    CalibrationSettings cs;
    cs.g = o.g;
    cs.detector.min_interval_s = o.min_pose_s;
    cs.detector.window_s = o.window_s;
    cs.gyro_fit = !o.no_gyro_fit;
    cs.progress = progress;
    const CalibrationResult r = calibrate_imu(rec.samples, cs);

    ImuCalibration cal = r.calibration();
    cal.device_serial = !o.serial.empty()        ? o.serial
                        : !rec.device_id.empty() ? rec.device_id
                                                 : "unknown";
    cal.created_utc = bus::utc_now();
    cal.source = o.input;
    if (!o.sweep.empty()) {
      double ref = o.reference_c;
      if (!std::isfinite(ref)) {
        double sum = 0;
        int64_t n = 0;
        for (const auto& s : rec.samples) {
          if (std::isfinite(s.temperature_c)) {
            sum += s.temperature_c;
            ++n;
          }
        }
        if (n == 0) {
          throw std::runtime_error("--temperature-sweep: '" + o.input +
                                   "' has no temperature column: give the calibration's "
                                   "temperature with --reference-temp");
        }
        ref = sum / n;
      }
      progress("reading the temperature sweep " + o.sweep);
      const Record sweep = read_record(o.sweep, o);
      if (!sweep.has_temperature)
        throw std::runtime_error("'" + o.sweep + "' has no temperature column (temp_c)");
      cal.temperature = temperature_model_from_sweep(sweep.samples, ref);
      progress("bias-temperature polynomial of order " + std::to_string(cal.temperature.order) +
               " over " + std::to_string(cal.temperature.span_c) + " degC, about " +
               std::to_string(ref) + " degC");
    }
    if (!o.out.empty()) {
      save_calibration_file(o.out, cal);
      progress("wrote " + o.out);
    }
    if (!o.summary.empty()) {
      std::ofstream f(o.summary);
      f << summary_json(o, rec, r, cal).dump(2) << "\n";
      if (!f) throw std::runtime_error("cannot write '" + o.summary + "'");
      progress("wrote " + o.summary);
    }
    // The result on stdout, for a person.
    const auto& a = r.accel.model;
    const auto& g = r.gyro.model;
    std::printf("g used: %.6f m/s^2\n", o.g);
    std::printf("static poses: %zu (threshold %.3g x noise floor)\n", r.detection.intervals.size(),
                r.detection.threshold_factor);
    std::printf(
        "accel  K = [%.6f %.6f %.6f]  b = [%.5f %.5f %.5f] m/s^2  misalignment = [%.4f %.4f %.4f] "
        "deg\n",
        a.scale[0], a.scale[1], a.scale[2], a.bias[0], a.bias[1], a.bias[2],
        rad_to_deg(r.accel.misalignment_rad[0]), rad_to_deg(r.accel.misalignment_rad[1]),
        rad_to_deg(r.accel.misalignment_rad[2]));
    std::printf("gyro   K = [%.6f %.6f %.6f]  b = [%.6f %.6f %.6f] rad/s%s\n", g.scale[0],
                g.scale[1], g.scale[2], g.bias[0], g.bias[1], g.bias[2],
                r.gyro_fitted ? "" : "  (bias only)");
    std::printf("held-out |a0|-g MAE: %.3g g before, %.3g g after calibration\n",
                r.held_out.accel_mae_before_m_s2 / o.g, r.held_out.accel_mae_after_m_s2 / o.g);
    return 0;
  });
}

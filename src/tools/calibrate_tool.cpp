#include "tools/calibrate_tool.hpp"

#include "bus/clock.hpp"
#include "bus/imu_log_import.hpp"
#include "calibration/calibration_file.hpp"
#include "calibration/calibration_summary.hpp"
#include "records/imu_record_files.hpp"
#include "streams/xdf_record.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace forearm {
namespace {

struct Record {
  std::vector<ImuSample> samples;
  std::string device_id;
  bool has_temperature = false;
};

// Any supported file into samples. Gaps are let through: the calibration skips a rotation that
// contains one, and a pose is a pose either way.
Record read_record(const std::string& path, const CalibrateToolSettings& o) {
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
    const XdfStreamSettings xdf{o.xdf_stream, o.device_profile};
    info = probe_xdf_record(path, rs, xdf);
    r.samples.reserve(info.rows);
    stream_xdf_record(info, rs, xdf, sink);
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

}  // namespace

int run_calibrate_tool(const CalibrateToolSettings& o) {
  auto progress = [&](const std::string& line) {
    if (!o.quiet) std::fprintf(stderr, "forearm-calibrate: %s\n", line.c_str());
  };
  progress("reading " + o.input);
  const Record rec = read_record(o.input, o);
  progress(std::to_string(rec.samples.size()) + " samples");

  CalibrationSettings cs = o.calibration;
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
    write_calibration_summary(o.summary,
                              calibration_summary_json(r, cal, cs, o.input, rec.has_temperature));
    progress("wrote " + o.summary);
  }
  // The result on stdout, for a person.
  const auto& a = r.accel.model;
  const auto& g = r.gyro.model;
  std::printf("g used: %.6f m/s^2\n", cs.g);
  std::printf("static poses: %zu (rate threshold %.3g deg/s)\n", r.detection.intervals.size(),
              rad_to_deg(r.detection.rate_threshold_rad_s));
  std::printf(
      "accel  K = [%.6f %.6f %.6f]  b = [%.5f %.5f %.5f] m/s^2  misalignment = [%.4f %.4f %.4f] "
      "deg\n",
      a.scale[0], a.scale[1], a.scale[2], a.bias[0], a.bias[1], a.bias[2],
      rad_to_deg(r.accel.misalignment_rad[0]), rad_to_deg(r.accel.misalignment_rad[1]),
      rad_to_deg(r.accel.misalignment_rad[2]));
  std::printf("gyro   K = [%.6f %.6f %.6f]  b = [%.6f %.6f %.6f] rad/s%s\n", g.scale[0], g.scale[1],
              g.scale[2], g.bias[0], g.bias[1], g.bias[2], r.gyro_fitted ? "" : "  (bias only)");
  std::printf("held-out |a0|-g MAE: %.3g g before, %.3g g after calibration\n",
              r.held_out.accel_mae_before_m_s2 / cs.g, r.held_out.accel_mae_after_m_s2 / cs.g);
  return 0;
}

}  // namespace forearm

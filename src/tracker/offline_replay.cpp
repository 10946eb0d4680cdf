#include "tracker/offline_replay.hpp"

#include "bus/imu_log_import.hpp"
#include "records/imu_record_files.hpp"
#include "streams/xdf_record.hpp"

#include <chrono>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>

namespace forearm {

namespace {

struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f) std::fclose(f);
  }
};

}  // namespace

OfflineReplayReport run_offline_replay(const OfflineReplaySettings& s) {
  const auto wall_start = std::chrono::steady_clock::now();
  const RecordFormat format = detect_record_format(s.input);
  if (format == RecordFormat::kRawF64) {
    throw std::runtime_error(
        "'" + s.input +
        "': --replay reads an lcm-logger log, a CSV (t,ax,ay,az,gx,gy,gz) or an XDF file");
  }
  // The tracker decides about gaps; the readers only refuse what cannot be used at all.
  RecordReadSettings csv;
  csv.gap_factor = INFINITY;
  const XdfStreamSettings xdf{s.xdf_stream, s.device_profile};
  bus::ImuLogReadSettings log;
  log.channel = s.channel;
  log.gap_factor = INFINITY;
  log.allow_gaps = true;
  const RecordInfo info = format == RecordFormat::kCsv   ? probe_csv(s.input, csv)
                          : format == RecordFormat::kXdf ? probe_xdf_record(s.input, csv, xdf)
                                                         : bus::probe_imu_log(s.input, log);
  for (int c = kColTime; c <= kColGz; ++c) {
    if (!info.present[c]) {
      throw std::runtime_error("'" + s.input + "' has no column " + record_column_name(c) +
                               ": --replay needs t,ax,ay,az,gx,gy,gz");
    }
  }

  std::unique_ptr<std::FILE, FileCloser> out(std::fopen(s.output.c_str(), "w"));
  if (!out) throw std::runtime_error("cannot write '" + s.output + "': " + std::strerror(errno));
  std::fprintf(
      out.get(),
      "t,qw,qx,qy,qz,bias_gx_rad_s,bias_gy_rad_s,bias_gz_rad_s,still,phi1_rad,phi2_rad,active%s\n",
      s.position ? ",px_m,py_m,pz_m,zupt" : "");
  PositionTrackingSettings pts = s.position_tracking;
  pts.g = s.tracker.estimation.bias.g;  // one gravity for the tracker and the position
  PositionTrackingState position;

  Tracker tracker(s.tracker);
  OfflineReplayReport report;
  double t0 = NAN, t_last = NAN, t_prev = NAN;
  bool activated = false;
  const RecordSink sink = [&](const double* rows, int64_t n, int64_t first_row) {
    for (int64_t i = 0; i < n; ++i) {
      const double* r = rows + i * kRecordCols;
      ImuSample sample;
      sample.device_time_us = std::llround(r[kColTime] * 1e6);
      sample.counter = first_row + i;
      sample.accel_m_s2 = Vec3(r[kColAx], r[kColAy], r[kColAz]);
      sample.gyro_rad_s = Vec3(r[kColGx], r[kColGy], r[kColGz]);
      sample.temperature_c = r[kColTemp];
      const double t = double(sample.device_time_us) * 1e-6;
      if (std::isnan(t0)) t0 = t;
      const TrackerOutput o = tracker.on_imu(sample, first_row + i, t);
      if (!activated && s.activate_after_s >= 0.0 && t - t0 >= s.activate_after_s) {
        tracker.activate("replay");
        activated = true;
      }
      ++report.samples;
      report.integrated += o.integrated;
      report.restarts += !o.integrated;
      t_last = t;
      const OrientationEstimatorState& e = tracker.estimation();
      const Vec2& phi = tracker.setpoint();
      std::fprintf(out.get(), "%.6f,%.12g,%.12g,%.12g,%.12g,%.9g,%.9g,%.9g,%d,%.9g,%.9g,%d", t,
                   o.q_ns.w(), o.q_ns.x(), o.q_ns.y(), o.q_ns.z(), e.bias_rad_s.x(),
                   e.bias_rad_s.y(), e.bias_rad_s.z(), e.still ? 1 : 0, phi.x(), phi.y(),
                   tracker.control_active() ? 1 : 0);
      if (s.position) {
        // The tracker's own sample (calibrated, if a calibration is in effect) would be better
        // still; the raw one differs only by the calibration.
        const double dt = o.integrated && !std::isnan(t_prev) ? t - t_prev : 0.0;
        if (is_finite(sample)) {
          position_tracking_step(pts, position, sample.accel_m_s2, sample.gyro_rad_s - e.bias_rad_s,
                                 dt, e.still);
        }
        const Vec3 p = position.started ? position.s_m : Vec3::Constant(NAN);
        std::fprintf(out.get(), ",%.9g,%.9g,%.9g,%d", p.x(), p.y(), p.z(),
                     position.zero_velocity ? 1 : 0);
      }
      std::fputc('\n', out.get());
      t_prev = t;
    }
  };
  if (format == RecordFormat::kCsv) {
    stream_csv(info, csv, sink);
  } else if (format == RecordFormat::kXdf) {
    stream_xdf_record(info, csv, xdf, sink);
  } else {
    bus::stream_imu_log(info, log, sink);
  }
  if (std::fflush(out.get()) != 0 || std::ferror(out.get())) {
    throw std::runtime_error("writing '" + s.output + "' failed: " + std::strerror(errno));
  }
  report.duration_s = report.samples > 0 ? t_last - t0 : 0.0;
  report.zero_velocity_updates = position.zero_velocity_updates;
  report.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return report;
}

}  // namespace forearm

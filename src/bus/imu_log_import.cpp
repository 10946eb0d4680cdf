#include "bus/imu_log_import.hpp"

#include "bus/log_reader.hpp"
#include "forearm/imu_sample_t.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace forearm::bus {

namespace {

std::string event_where(const std::string& path, int64_t event) {
  return "'" + path + "': event " + std::to_string(event);
}

void decode_or_throw(const LogEvent& e, imu_sample_t& m, const std::string& path, int64_t event) {
  if (!decode(e, m)) {
    throw std::runtime_error(event_where(path, event) + " on channel " + *e.channel +
                             " is not an imu_sample_t");
  }
}

}  // namespace

RecordInfo probe_imu_log(const std::string& path, const ImuLogReadSettings& s) {
  RecordInfo info;
  info.path = path;
  info.format = RecordFormat::kLcmLog;
  std::vector<double> times;
  int64_t samples = 0, with_temp = 0, event = 0;
  imu_sample_t m;
  for_each_log_event(path, [&](const LogEvent& e) {
    ++event;
    if (*e.channel != s.channel) return;
    decode_or_throw(e, m, path, event);
    if (samples == 0) info.device_id = m.device_id;
    if (times.size() < 2000) times.push_back(m.device_time_us * 1e-6);
    if (m.flags & imu_sample_t::FLAG_TEMPERATURE_VALID) ++with_temp;
    ++samples;
  });
  if (samples == 0) {
    throw std::runtime_error("'" + path + "': no events on channel '" + s.channel + "' (" +
                             std::to_string(event) +
                             " events on other channels); pick the channel with --channel");
  }
  info.rows = samples;
  for (int c = kColTime; c <= kColGz; ++c) info.present[c] = true;
  info.present[kColTemp] = with_temp == samples;
  const double from_t = rate_from_timestamps(times, "'" + path + "' channel " + s.channel);
  if (s.rate_hz > 0 && std::fabs(from_t - s.rate_hz) > 0.01 * s.rate_hz) {
    std::ostringstream o;
    o << "'" << path << "': --rate " << s.rate_hz << " Hz disagrees with the device clock ("
      << from_t << " Hz)";
    throw std::runtime_error(o.str());
  }
  info.rate_hz = from_t;
  return info;
}

int64_t stream_imu_log(const RecordInfo& info, const ImuLogReadSettings& s,
                       const RecordSink& sink) {
  const int64_t chunk = std::max<int64_t>(1, s.chunk_rows);
  std::vector<double> rows(chunk * kRecordCols, NAN);
  int64_t in_chunk = 0, row = 0, first_row = 0, event = 0;
  TimestampCheck tc;
  tc.period_s = 1.0 / info.rate_hz;
  tc.gap_factor = s.gap_factor;
  imu_sample_t m;
  for_each_log_event(info.path, [&](const LogEvent& e) {
    ++event;
    if (*e.channel != s.channel) return;
    decode_or_throw(e, m, info.path, event);
    const std::string where = event_where(info.path, event);
    if (row > 0 && !s.allow_gaps && (m.flags & imu_sample_t::FLAG_GAP_BEFORE)) {
      throw std::runtime_error(where +
                               ": the device counter skipped before this sample (FLAG_GAP_BEFORE); "
                               "the Allan deviation needs an unbroken record");
    }
    double* out = rows.data() + in_chunk * kRecordCols;
    out[kColTime] = m.device_time_us * 1e-6;
    for (int k = 0; k < 3; ++k) {
      out[kColAx + k] = m.accel_m_s2[k];
      out[kColGx + k] = m.gyro_rad_s[k];
    }
    out[kColTemp] = info.present[kColTemp] ? m.temperature_c : NAN;
    for (int c = kColAx; c <= (info.present[kColTemp] ? kColTemp : kColGz); ++c) {
      if (!std::isfinite(out[c])) {
        throw std::runtime_error(where + ": field " + record_column_name(c) + " is " +
                                 (std::isnan(out[c]) ? "NaN" : "infinite"));
      }
    }
    check_timestamp(tc, out[kColTime], where);
    ++row;
    if (++in_chunk == chunk) {
      sink(rows.data(), in_chunk, first_row);
      first_row = row;
      in_chunk = 0;
    }
  });
  if (in_chunk > 0) sink(rows.data(), in_chunk, first_row);
  return row;
}

}  // namespace forearm::bus

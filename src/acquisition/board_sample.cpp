#include "acquisition/board_sample.hpp"

#include "forearm/imu_sample_t.hpp"

namespace forearm {

void append_board_sample(const hid::RawSample& raw, const hid::DeviceConfig& config,
                         hid::SampleClock& clock, BoardSampleStats& stats,
                         std::vector<SourceReading>& out) {
  const hid::Step st = hid::step(clock, raw.counter, raw.timestamp_us, config.odr_hz);
  if (st.kind == hid::StepKind::kDuplicate) {
    ++stats.duplicates;
    return;
  }
  SourceReading r;
  if (st.kind == hid::StepKind::kGap) {
    r.flags |= imu_sample_t::FLAG_GAP_BEFORE;
    ++stats.gaps;
    stats.missing += st.missing;
  }
  if (st.restarted) ++stats.restarts;
  const hid::SiSample si = hid::to_si(raw, config);
  r.imu.counter = st.counter;
  r.imu.device_time_us = st.time_us;
  r.imu.gyro_rad_s = si.gyro_rad_s;
  r.imu.accel_m_s2 = si.accel_m_s2;
  r.imu.temperature_c = si.temperature_c;  // NaN unless valid: the node sets the flag from that
  if (si.gyro_saturated) r.flags |= imu_sample_t::FLAG_GYRO_SATURATED;
  if (si.accel_saturated) r.flags |= imu_sample_t::FLAG_ACCEL_SATURATED;
  if (si.mag_valid) r.mag_ut = si.mag_ut;
  r.emg_v = si.emg_v;
  out.push_back(std::move(r));
  ++stats.samples;
}

std::vector<std::string> describe(const BoardSampleStats& s) {
  std::vector<std::string> parts;
  if (s.duplicates > 0)
    parts.push_back(std::to_string(s.duplicates) + " duplicate samples dropped");
  if (s.missing > 0)
    parts.push_back(std::to_string(s.missing) + " samples missing in " + std::to_string(s.gaps) +
                    " gaps");
  return parts;
}

}  // namespace forearm

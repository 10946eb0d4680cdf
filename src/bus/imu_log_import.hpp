#pragma once
// Reading a static IMU record from an lcm-logger log: the imu_sample_t events of one channel
// (default "IMU", or prefix + "IMU"), as canonical noise-record rows (records/imu_record.hpp):
// t = device_time_us (the device clock, not the host's), specific force, rate, and temperature
// when every sample has FLAG_TEMPERATURE_VALID. Events of other channels are skipped. An event
// that does not decode, a non-finite value, a device-clock step back or gap, or a
// FLAG_GAP_BEFORE sample is an error naming the file and the event number (unless allow_gaps).
// probe_imu_log also reports the device_id of the first sample.

#include "records/imu_record.hpp"

#include <string>

namespace forearm::bus {

struct ImuLogReadSettings {
  std::string channel = "IMU";
  double rate_hz = 0.0;  // 0: from the device clock
  int64_t chunk_rows = 1 << 16;
  double gap_factor = 1.5;
  // Accept samples flagged FLAG_GAP_BEFORE (calibration copes with gaps: it skips the rotation
  // that contains one); the Allan deviation cannot, so the default refuses them.
  bool allow_gaps = false;
};

RecordInfo probe_imu_log(const std::string& path, const ImuLogReadSettings& settings);
int64_t stream_imu_log(const RecordInfo& info, const ImuLogReadSettings& settings,
                       const RecordSink& sink);

}  // namespace forearm::bus

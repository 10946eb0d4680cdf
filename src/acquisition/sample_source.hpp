#pragma once
// Where samples come from: the simulator, a USB HID device, an LSL stream, or a recording.
// forearm-acquire publishes whatever a SampleSource yields, the same way for each, so the rest of
// the system cannot tell them apart (except by the device id and the FLAG_SIMULATED bit).
//
// A source paces itself: the simulator and real-time replay wait for each sample's time, a
// device waits for its next report. read() returns at the latest at the caller's deadline so the
// node can publish its status and notice a stop request.

#include "acquisition/simulated_imu.hpp"
#include "common/imu_sample.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace forearm {

struct SourceReading {
  ImuSample imu;                  // imu.device_time_us is the reading's device time in either case
  bool has_imu = true;            // false: EMG only (a device whose EMG streams on its own clock)
  int32_t flags = 0;              // imu_sample_t::FLAG_* bits
  std::optional<ImuTruth> truth;  // simulated sources only
  std::vector<double>
      emg_v;  // EMG envelopes that came with this sample, if any; NaN: channel not measured
  std::optional<Vec3> mag_ut;  // magnetometer, when the device has a valid reading
  // Host time of the reading (µs since the epoch), when the source knows it better than "now"
  // (e.g. LSL's timestamps mapped to the host clock); unset: the node stamps the publish time.
  std::optional<int64_t> host_utime;
};

enum class SourceState {
  kStreaming,
  kDeviceLost,  // temporarily without data (unplugged); the source keeps retrying
  kFinished,    // the script or the recording ended; no more readings
};

class SampleSource {
 public:
  virtual ~SampleSource() = default;

  virtual std::string kind() const = 0;       // "sim", "hid", "lsl", "replay"
  virtual std::string device_id() const = 0;  // serial, "sim:<seed>", or the log's device id
  virtual double rate_hz() const = 0;         // nominal output rate

  // Appends the readings that became due by `deadline_ns` (CLOCK_MONOTONIC) to `out`; waits at
  // most until then.
  virtual SourceState read(std::vector<SourceReading>& out, int64_t deadline_ns) = 0;

  virtual std::string message() const { return {}; }  // for people, in ACQUIRE_STATUS
  virtual int64_t device_gaps() const { return 0; }
  virtual int64_t late_wakeups() const { return 0; }
};

}  // namespace forearm

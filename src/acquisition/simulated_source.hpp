#pragma once
// The simulated IMU as a SampleSource: sample k is due at start + k / rate on the monotonic
// clock. Absolute deadlines keep the stream free of cumulative drift, whatever one wake-up costs.

#include "acquisition/sample_source.hpp"
#include "acquisition/simulated_imu.hpp"

namespace forearm {

class SimulatedSource : public SampleSource {
 public:
  // duration_s = 0: endless. The clock starts at the first read().
  SimulatedSource(SimulatedImuSettings settings, double duration_s);

  std::string kind() const override { return "sim"; }
  std::string device_id() const override;
  double rate_hz() const override { return imu_.settings().rate_hz; }
  SourceState read(std::vector<SourceReading>& out, int64_t deadline_ns) override;
  int64_t late_wakeups() const override { return late_; }

 private:
  SimulatedImu imu_;
  int64_t total_;   // samples to produce
  int64_t next_ = 0;
  int64_t start_ns_ = -1;
  int64_t late_ = 0;
};

}  // namespace forearm

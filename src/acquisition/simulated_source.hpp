#pragma once
// The simulated IMU (and, when scripted, the simulated sEMG electrodes) as a SampleSource:
// sample k is due at start + k / rate on the monotonic clock. Absolute deadlines keep the stream
// free of cumulative drift, whatever one wake-up costs. Dropped samples, when configured, are
// skipped the way a device loses them: the device counter jumps, and the reading after a drop
// carries FLAG_GAP_BEFORE.

#include "acquisition/sample_source.hpp"
#include "acquisition/simulated_emg.hpp"
#include "acquisition/simulated_imu.hpp"

#include <functional>
#include <optional>
#include <random>

namespace forearm {

struct SimulatedSourceSettings {
  double duration_s = 0.0;        // 0: endless
  double drop_probability = 0.0;  // per sample
  std::optional<EmgScript> emg;   // EMG envelopes published with every IMU sample
  // Called before each sample with its device time (s), e.g. to extend a live motion.
  std::function<void(double t_s, SimulatedImu& imu)> before_sample;
};

class SimulatedSource : public SampleSource {
 public:
  // The clock starts at the first read().
  SimulatedSource(SimulatedImuSettings imu, SimulatedSourceSettings settings);

  std::string kind() const override { return "sim"; }
  std::string device_id() const override;
  double rate_hz() const override { return imu_.settings().rate_hz; }
  SourceState read(std::vector<SourceReading>& out, int64_t deadline_ns) override;
  int64_t late_wakeups() const override { return late_; }
  int64_t device_gaps() const override { return gaps_; }

 private:
  SimulatedImu imu_;
  SimulatedSourceSettings settings_;
  std::optional<SimulatedEmg> emg_;
  int64_t total_;  // samples to produce
  int64_t next_ = 0;
  int64_t start_ns_ = -1;
  int64_t late_ = 0;
  int64_t gaps_ = 0;
  bool gap_pending_ = false;
  std::mt19937_64 drop_rng_;
};

}  // namespace forearm

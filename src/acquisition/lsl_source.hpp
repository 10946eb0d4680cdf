#pragma once
// An IMU stream (and optionally an EMG stream) of the Lab Streaming Layer as a SampleSource:
// the instruments a lab already owns, through their LSL apps.
//
// Every LSL sample becomes one reading. Its device time is the LSL timestamp as the outlet
// stamped it (µs); its host time is that timestamp plus the inlet's time_correction(), moved from
// LSL's clock to the epoch (lsl::epoch_minus_local_clock_s), so latency and gaps compare with
// every other message on the bus. The counter runs on over reconnections; with a nominal rate, a
// step of more than 1.5 periods flags FLAG_GAP_BEFORE (irregular streams: no gap detection).
// EMG from its own stream gives EMG-only readings on the EMG stream's timestamps; raw sEMG
// (a profile's "raw": true) goes through streams/emg_envelope first.
//
// Each stream is read continuously on a thread of its own (an inlet that loses its outlet
// discards what it still holds). When the outlet goes away the source reports kDeviceLost ("LSL
// stream 'X' lost; waiting for a stream matching type='IMU'"), re-resolves the predicate every
// half second and resumes on whatever outlet matches, also one with another source_id (inlets
// are made with recover = false: liblsl's recovery only finds the same source_id).
//
// Non-finite channel values are passed on as they are: the tracker rejects such a sample and
// says why, which is more useful than a sample silently dropped here.

#include "acquisition/sample_source.hpp"
#include "streams/device_profile.hpp"

#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace forearm {

struct LslSourceSettings {
  std::string imu_predicate = "type='IMU'";  // "": no IMU stream
  std::string emg_predicate;                 // "": no EMG stream
  std::optional<ImuProfile> imu_profile;
  std::optional<EmgProfile> emg_profile;
  double first_wait_s = 10.0;     // at start: how long to wait for each stream before giving up
  double resolve_period_s = 0.5;  // while lost: how often to look again
};

class LslStreamReader;

class LslSource : public SampleSource {
 public:
  explicit LslSource(LslSourceSettings settings);
  ~LslSource() override;

  // Finds the streams and checks their layout; throws std::runtime_error with one line a person
  // can act on (no stream matching, which streams there are, a channel without a unit…).
  void start();

  std::string kind() const override { return "lsl"; }
  std::string device_id() const override { return device_id_; }
  double rate_hz() const override { return rate_hz_; }
  SourceState read(std::vector<SourceReading>& out, int64_t deadline_ns) override;
  std::string message() const override;
  int64_t device_gaps() const override;

  // Called by the stream threads: readings to hand to the next read(), and a state change
  // (loss, error) that read() must report at once.
  void deliver(std::vector<SourceReading>& readings);
  void wake();

 private:
  LslSourceSettings settings_;
  std::vector<std::unique_ptr<LslStreamReader>> readers_;
  std::string device_id_ = "lsl";
  double rate_hz_ = 0.0;

  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<SourceReading> pending_;
};

}  // namespace forearm

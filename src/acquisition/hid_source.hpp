#pragma once
// The forearm IMU board (docs/hid_protocol.md) as a SampleSource, over any hid::Transport.
//
// At start it opens the device and reads its feature report (ranges, rate, serial), then turns
// every input report into SI samples stamped with the device clock (unwrapped), flags gaps,
// and skips malformed reports, counting them and naming the last one in message(). When the
// device goes away it reports kDeviceLost ("disconnected: retrying in 0.1 s"), reopens the same
// board with exponential back-off, and resumes, with counter and clock going on monotonically.
// The read() that notices the loss returns kDeviceLost together with any readings it got before
// it; those are good and the node publishes them first.

#include "acquisition/board_sample.hpp"
#include "acquisition/hid_report.hpp"
#include "acquisition/hid_sample_clock.hpp"
#include "acquisition/hid_transport.hpp"
#include "acquisition/board_link.hpp"
#include "acquisition/sample_source.hpp"

#include <memory>
#include <string>

namespace forearm {

struct HidSourceSettings {
  hid::DeviceSelector device{hid::kVendorId, hid::kProductId, ""};
  double backoff_initial_s = 0.1;  // first retry after a disconnect
  double backoff_max_s = 2.0;      // the delay doubles up to this
};

struct HidSourceStats : BoardSampleStats {
  int64_t reports = 0;    // input reports received
  int64_t malformed = 0;  // reports skipped as malformed
  std::string last_malformed;
};

class HidSource : public SampleSource {
 public:
  HidSource(std::unique_ptr<hid::Transport> transport, HidSourceSettings settings);

  // Opens the device and reads its configuration; throws std::runtime_error saying why not
  // (no device, no permission, feature report missing or garbled). Call once, before read().
  void start();

  std::string kind() const override { return "hid"; }
  std::string device_id() const override { return device_id_; }
  double rate_hz() const override { return config_.odr_hz; }
  SourceState read(std::vector<SourceReading>& out, int64_t deadline_ns) override;
  std::string message() const override;
  int64_t device_gaps() const override { return stats_.gaps; }

  const HidSourceStats& stats() const { return stats_; }
  const hid::DeviceConfig& config() const { return config_; }
  const hid::DeviceInfo& device() const { return device_; }

 private:
  bool try_open(std::string& error);
  void handle_report(const std::vector<uint8_t>& bytes, std::vector<SourceReading>& out);
  void on_disconnect(int64_t now_ns);

  std::unique_ptr<hid::Transport> transport_;
  HidSourceSettings settings_;
  hid::DeviceConfig config_;
  hid::DeviceInfo device_;
  std::string device_id_;
  hid::SampleClock clock_;
  HidSourceStats stats_;
  std::vector<uint8_t> buffer_;

  BoardLink link_;
};

}  // namespace forearm

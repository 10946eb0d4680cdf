#pragma once
// A transport that plays a capture file (hid_capture.hpp) back as if the board were plugged in:
// the same reports, at the same pace (scaled by `speed`; 0 = as fast as possible), with the same
// disconnects. After a 'D' record the device is absent until the next record's time, so the
// driver's back-off and reconnect run as they did live. The end of the capture ends the stream.

#include "acquisition/hid_capture.hpp"
#include "acquisition/hid_transport.hpp"

#include <memory>

namespace forearm::hid {

class RecordedTransport : public Transport {
 public:
  RecordedTransport(Capture capture, double speed);

  std::vector<DeviceInfo> enumerate(uint16_t vendor_id, uint16_t product_id) override;
  std::optional<DeviceInfo> open(const DeviceSelector& selector, std::string& error) override;
  ReadStatus read(std::vector<uint8_t>& report, int timeout_ms) override;
  bool get_feature_report(uint8_t report_id, std::vector<uint8_t>& report,
                          std::string& error) override;
  void close() override { open_ = false; }
  bool ended() const override { return next_ >= capture_.records.size(); }

 private:
  int64_t due_ns(const CaptureRecord& r) const;  // monotonic time at which r plays

  Capture capture_;
  double speed_;
  size_t next_ = 0;
  bool open_ = false;
  int64_t start_ns_ = -1;         // monotonic time of host_us = 0, set by the first open()
  std::vector<uint8_t> feature_;  // the feature report of the current connection
};

// Reads `path`; throws with the file's name when it cannot be read or parsed.
std::unique_ptr<Transport> make_recorded_transport(const std::string& path, double speed);

}  // namespace forearm::hid

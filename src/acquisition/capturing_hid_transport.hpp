#pragma once
// A transport that passes everything through to another one and writes what came back (feature
// reports, input reports, disconnects) into a capture file: --hid-capture FILE. The capture
// replays through RecordedTransport, so a fault seen with a real board becomes a test case.

#include "acquisition/hid_capture.hpp"
#include "acquisition/hid_transport.hpp"

#include <memory>

namespace forearm::hid {

class CapturingTransport : public Transport {
 public:
  // Throws when `path` cannot be written.
  CapturingTransport(std::unique_ptr<Transport> inner, const std::string& path);

  std::vector<DeviceInfo> enumerate(uint16_t vendor_id, uint16_t product_id) override {
    return inner_->enumerate(vendor_id, product_id);
  }
  std::optional<DeviceInfo> open(const DeviceSelector& selector, std::string& error) override;
  ReadStatus read(std::vector<uint8_t>& report, int timeout_ms) override;
  bool get_feature_report(uint8_t report_id, std::vector<uint8_t>& report,
                          std::string& error) override;
  void close() override { inner_->close(); }
  bool ended() const override { return inner_->ended(); }

 private:
  int64_t now_us() const;

  std::unique_ptr<Transport> inner_;
  CaptureWriter writer_;
  int64_t start_ns_;
  bool wrote_device_ = false;
};

}  // namespace forearm::hid

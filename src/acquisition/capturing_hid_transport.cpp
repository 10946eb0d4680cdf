#include "acquisition/capturing_hid_transport.hpp"

#include "bus/clock.hpp"

namespace forearm::hid {

CapturingTransport::CapturingTransport(std::unique_ptr<Transport> inner, const std::string& path)
    : inner_(std::move(inner)), writer_(path), start_ns_(bus::monotonic_ns()) {}

int64_t CapturingTransport::now_us() const { return (bus::monotonic_ns() - start_ns_) / 1000; }

std::optional<DeviceInfo> CapturingTransport::open(const DeviceSelector& selector,
                                                   std::string& error) {
  auto d = inner_->open(selector, error);
  if (d && !wrote_device_) {
    writer_.write_device(*d);  // the first device opened; a reconnect reopens the same serial
    wrote_device_ = true;
  }
  return d;
}

ReadStatus CapturingTransport::read(std::vector<uint8_t>& report, int timeout_ms) {
  const ReadStatus s = inner_->read(report, timeout_ms);
  if (!wrote_device_) return s;
  if (s == ReadStatus::kData) writer_.write({'I', now_us(), report});
  if (s == ReadStatus::kDisconnected) writer_.write({'D', now_us(), {}});
  return s;
}

bool CapturingTransport::get_feature_report(uint8_t report_id, std::vector<uint8_t>& report,
                                            std::string& error) {
  const bool ok = inner_->get_feature_report(report_id, report, error);
  if (ok && wrote_device_) writer_.write({'F', now_us(), report});
  return ok;
}

}  // namespace forearm::hid

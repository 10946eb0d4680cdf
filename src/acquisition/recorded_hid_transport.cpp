#include "acquisition/recorded_hid_transport.hpp"

#include "bus/clock.hpp"

#include <algorithm>
#include <cmath>

namespace forearm::hid {

RecordedTransport::RecordedTransport(Capture capture, double speed)
    : capture_(std::move(capture)), speed_(speed) {}

int64_t RecordedTransport::due_ns(const CaptureRecord& r) const {
  if (speed_ <= 0) return 0;
  return start_ns_ + int64_t(std::llround(double(r.host_us) * 1000.0 / speed_));
}

std::vector<DeviceInfo> RecordedTransport::enumerate(uint16_t vendor_id, uint16_t product_id) {
  const DeviceInfo& d = capture_.device;
  if ((vendor_id == 0 || vendor_id == d.vendor_id) &&
      (product_id == 0 || product_id == d.product_id))
    return {d};
  return {};
}

std::optional<DeviceInfo> RecordedTransport::open(const DeviceSelector& selector,
                                                  std::string& error) {
  if (start_ns_ < 0) {
    start_ns_ = bus::monotonic_ns();
    if (!capture_.records.empty() && speed_ > 0) {
      // The capture's first record plays now, whatever its host time.
      start_ns_ -=
          int64_t(std::llround(double(capture_.records.front().host_us) * 1000.0 / speed_));
    }
  }
  if (!selector.matches(capture_.device)) {
    error = "the capture " + capture_.device.path + " holds device " +
            to_string(DeviceSelector{capture_.device.vendor_id, capture_.device.product_id,
                                     capture_.device.serial}) +
            ", not " + to_string(selector);
    return std::nullopt;
  }
  if (ended()) {
    error = "the capture " + capture_.device.path + " has ended";
    return std::nullopt;
  }
  if (due_ns(capture_.records[next_]) > bus::monotonic_ns()) {
    error = "device absent (as in the capture)";
    return std::nullopt;
  }
  open_ = true;
  feature_.clear();
  if (capture_.records[next_].kind == 'F') feature_ = capture_.records[next_++].bytes;
  return capture_.device;
}

ReadStatus RecordedTransport::read(std::vector<uint8_t>& report, int timeout_ms) {
  if (!open_) return ReadStatus::kDisconnected;
  const int64_t limit_ns = bus::monotonic_ns() + int64_t(std::max(0, timeout_ms)) * 1000000;
  while (!ended()) {
    const CaptureRecord& r = capture_.records[next_];
    const int64_t due = due_ns(r);
    if (due > limit_ns) {
      bus::sleep_until_monotonic_ns(limit_ns);
      return ReadStatus::kTimeout;
    }
    bus::sleep_until_monotonic_ns(due);
    ++next_;
    switch (r.kind) {
      case 'F':  // re-read mid-stream: the configuration of this connection from now on
        feature_ = r.bytes;
        continue;
      case 'D':
        open_ = false;
        return ReadStatus::kDisconnected;
      default:
        report = r.bytes;
        return ReadStatus::kData;
    }
  }
  return ReadStatus::kEnded;
}

bool RecordedTransport::get_feature_report(uint8_t report_id, std::vector<uint8_t>& report,
                                           std::string& error) {
  if (!open_) {
    error = "device not open";
    return false;
  }
  if (feature_.empty() || feature_[0] != report_id) {
    error =
        "the capture holds no feature report " + std::to_string(report_id) + " for this connection";
    return false;
  }
  report = feature_;
  return true;
}

std::unique_ptr<Transport> make_recorded_transport(const std::string& path, double speed) {
  return std::make_unique<RecordedTransport>(read_capture(path), speed);
}

}  // namespace forearm::hid

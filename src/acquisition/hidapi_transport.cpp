#include "acquisition/hidapi_transport.hpp"

#include <hidapi/hidapi.h>

#include <cwchar>
#include <mutex>
#include <stdexcept>

namespace forearm::hid {
namespace {

// hidapi speaks wchar_t; everything here is UTF-8.
std::string narrow(const wchar_t* w) {
  std::string out;
  if (w == nullptr) return out;
  for (; *w; ++w) {
    const uint32_t c = uint32_t(*w);
    if (c < 0x80) {
      out += char(c);
    } else if (c < 0x800) {
      out += char(0xC0 | (c >> 6));
      out += char(0x80 | (c & 0x3F));
    } else if (c < 0x10000) {
      out += char(0xE0 | (c >> 12));
      out += char(0x80 | ((c >> 6) & 0x3F));
      out += char(0x80 | (c & 0x3F));
    } else {
      out += char(0xF0 | (c >> 18));
      out += char(0x80 | ((c >> 12) & 0x3F));
      out += char(0x80 | ((c >> 6) & 0x3F));
      out += char(0x80 | (c & 0x3F));
    }
  }
  return out;
}

std::string last_error(hid_device* dev) {
  const std::string e = narrow(hid_error(dev));
  return e.empty() ? "unknown hidapi error" : e;
}

// hid_init() is not thread-safe and must run once per process.
void init_once() {
  static std::once_flag once;
  static int result = 0;
  std::call_once(once, [] { result = hid_init(); });
  if (result != 0) throw std::runtime_error("hidapi: hid_init failed: " + last_error(nullptr));
}

class HidapiTransport : public Transport {
 public:
  HidapiTransport() { init_once(); }
  ~HidapiTransport() override { close(); }

  std::vector<DeviceInfo> enumerate(uint16_t vendor_id, uint16_t product_id) override {
    std::vector<DeviceInfo> out;
    hid_device_info* list = hid_enumerate(vendor_id, product_id);
    for (hid_device_info* d = list; d != nullptr; d = d->next) {
      DeviceInfo info;
      info.vendor_id = d->vendor_id;
      info.product_id = d->product_id;
      info.serial = narrow(d->serial_number);
      info.manufacturer = narrow(d->manufacturer_string);
      info.product = narrow(d->product_string);
      info.path = d->path ? d->path : "";
      out.push_back(std::move(info));
    }
    hid_free_enumeration(list);
    return out;
  }

  std::optional<DeviceInfo> open(const DeviceSelector& selector, std::string& error) override {
    close();
    for (const DeviceInfo& d : enumerate(selector.vendor_id, selector.product_id)) {
      if (!selector.matches(d)) continue;
      dev_ = hid_open_path(d.path.c_str());
      if (dev_ == nullptr) {
        // Almost always permissions: hidraw nodes are root-only without a udev rule.
        error = "cannot open " + d.path + ": " + last_error(nullptr) +
                " (permissions? see the udev rule in docs/hid_protocol.md)";
        return std::nullopt;
      }
      return d;
    }
    error = "no device " + to_string(selector) + " present";
    return std::nullopt;
  }

  ReadStatus read(std::vector<uint8_t>& report, int timeout_ms) override {
    if (dev_ == nullptr) return ReadStatus::kDisconnected;
    report.resize(kBufferSize);
    const int n = hid_read_timeout(dev_, report.data(), report.size(), timeout_ms);
    if (n < 0) {
      report.clear();
      return ReadStatus::kDisconnected;  // hidraw: ENODEV/EIO once unplugged
    }
    report.resize(size_t(n));
    return n == 0 ? ReadStatus::kTimeout : ReadStatus::kData;
  }

  bool get_feature_report(uint8_t report_id, std::vector<uint8_t>& report,
                          std::string& error) override {
    if (dev_ == nullptr) {
      error = "device not open";
      return false;
    }
    report.assign(kBufferSize, 0);
    report[0] = report_id;
    const int n = hid_get_feature_report(dev_, report.data(), report.size());
    if (n < 0) {
      error = "GET_REPORT(feature " + std::to_string(report_id) + ") failed: " + last_error(dev_);
      report.clear();
      return false;
    }
    report.resize(size_t(n));
    return true;
  }

  void close() override {
    if (dev_ != nullptr) hid_close(dev_);
    dev_ = nullptr;
  }

 private:
  // One byte more than the protocol's reports, so an over-long report shows as the wrong length
  // instead of being cut to a plausible one.
  static constexpr size_t kBufferSize = 65;
  hid_device* dev_ = nullptr;
};

}  // namespace

std::unique_ptr<Transport> make_hidapi_transport() { return std::make_unique<HidapiTransport>(); }

}  // namespace forearm::hid

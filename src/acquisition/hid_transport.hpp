#pragma once
// The seam between the HID driver and the operating system: list devices, open one, read input
// reports, get a feature report. hidapi_transport.cpp talks to real hardware (hidraw);
// recorded_hid_transport replays a capture file; tests script their own. Everything above this
// interface (parsing, gaps, reconnection) is the same code whichever is underneath, so it is
// tested here, where there is no USB device at all.

#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace forearm::hid {

struct DeviceInfo {
  uint16_t vendor_id = 0;
  uint16_t product_id = 0;
  std::string serial;
  std::string manufacturer;
  std::string product;
  std::string path;  // OS path (/dev/hidrawN) or the capture file
};

// Which device to open. An empty serial matches any device with the VID:PID.
struct DeviceSelector {
  uint16_t vendor_id = 0;
  uint16_t product_id = 0;
  std::string serial;
  bool matches(const DeviceInfo& d) const {
    return d.vendor_id == vendor_id && d.product_id == product_id &&
           (serial.empty() || d.serial == serial);
  }
};

// "1209:A055" or "1209:A055:FA055-0001", the form --device takes.
inline std::string to_string(const DeviceSelector& s) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%04X:%04X", unsigned(s.vendor_id), unsigned(s.product_id));
  return s.serial.empty() ? std::string(buf) : std::string(buf) + ":" + s.serial;
}

enum class ReadStatus {
  kData,          // `report` holds one report (report id first)
  kTimeout,       // nothing within the timeout
  kDisconnected,  // the device is gone; close() and open() again later
  kEnded,         // no device will ever send again (a replayed capture ran out)
};

class Transport {
 public:
  virtual ~Transport() = default;

  // Devices present now with this VID:PID.
  virtual std::vector<DeviceInfo> enumerate(uint16_t vendor_id, uint16_t product_id) = 0;
  // Opens the first present device `selector` matches; nullopt with `error` set when none can be.
  virtual std::optional<DeviceInfo> open(const DeviceSelector& selector, std::string& error) = 0;
  // Waits at most timeout_ms (0: do not wait) for one input report.
  virtual ReadStatus read(std::vector<uint8_t>& report, int timeout_ms) = 0;
  // The feature report `report_id` (report id first); false with `error` set when it cannot be
  // read.
  virtual bool get_feature_report(uint8_t report_id, std::vector<uint8_t>& report,
                                  std::string& error) = 0;
  virtual void close() = 0;
  // True once no device can ever appear again (a replayed capture that ran out); a real bus
  // never ends.
  virtual bool ended() const { return false; }
};

// A vendor or product id, or a byte, as written in options and capture files: 1–4 hex digits,
// either case. False for anything else (out untouched).
inline bool parse_hex16(const std::string& text, uint16_t& out) {
  if (text.empty() || text.size() > 4) return false;
  unsigned v = 0;
  for (char c : text) {
    const int d = (c >= '0' && c <= '9')   ? c - '0'
                  : (c >= 'a' && c <= 'f') ? c - 'a' + 10
                  : (c >= 'A' && c <= 'F') ? c - 'A' + 10
                                           : -1;
    if (d < 0) return false;
    v = v * 16 + unsigned(d);
  }
  out = uint16_t(v);
  return true;
}

}  // namespace forearm::hid

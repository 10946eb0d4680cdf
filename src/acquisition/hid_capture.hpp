#pragma once
// HID capture files: every raw report a transport delivered, with host times, as text
// (docs/hid_protocol.md "Capture files"). Written while streaming with --hid-capture so a problem
// seen on a real board can be replayed through the same driver code, and written by tests to
// drive forearm-acquire without a device.

#include "acquisition/hid_transport.hpp"

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace forearm::hid {

inline constexpr int kCaptureVersion = 1;

struct CaptureRecord {
  char kind = 'I';      // 'F' feature report read at open, 'I' input report, 'D' disconnected
  int64_t host_us = 0;  // since the capture began
  std::vector<uint8_t> bytes;
};

struct Capture {
  DeviceInfo device;
  std::vector<CaptureRecord> records;
};

// Throws std::runtime_error naming the file (and the line, for a malformed one).
Capture read_capture(const std::string& path);
void write_capture(const std::string& path, const Capture& capture);

// Appends records as they happen; flushes a few times a second and on disconnects, so a crash
// loses little.
class CaptureWriter {
 public:
  explicit CaptureWriter(const std::string& path);  // throws when the file cannot be written
  ~CaptureWriter();
  CaptureWriter(const CaptureWriter&) = delete;
  CaptureWriter& operator=(const CaptureWriter&) = delete;

  void write_device(const DeviceInfo& device);  // once, before the first record
  void write(const CaptureRecord& record);

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  int64_t last_flush_us_ = 0;
};

}  // namespace forearm::hid

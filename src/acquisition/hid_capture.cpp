#include "acquisition/hid_capture.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace forearm::hid {
namespace {

std::string device_line(const DeviceInfo& d) {
  char id[16];
  std::snprintf(id, sizeof id, "%04X:%04X", unsigned(d.vendor_id), unsigned(d.product_id));
  return std::string("device ") + id + " " + (d.serial.empty() ? "-" : d.serial) +
         (d.product.empty() ? "" : " " + d.product);
}

std::string record_line(const CaptureRecord& r) {
  std::string line = std::string(1, r.kind) + " " + std::to_string(r.host_us);
  char hex[4];
  for (uint8_t b : r.bytes) {
    std::snprintf(hex, sizeof hex, " %02x", unsigned(b));
    line += hex;
  }
  return line;
}

}  // namespace

Capture read_capture(const std::string& path) {
  std::ifstream in(path);
  if (!in)
    throw std::runtime_error("cannot open the HID capture '" + path + "': " + std::strerror(errno));
  Capture capture;
  std::string line;
  int line_no = 0;
  bool have_magic = false, have_device = false;
  int64_t last_us = 0;
  const auto bad = [&](const std::string& why) {
    return std::runtime_error("HID capture '" + path + "' line " + std::to_string(line_no) + ": " +
                              why);
  };
  while (std::getline(in, line)) {
    ++line_no;
    if (const size_t hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream words(line);
    std::string first;
    if (!(words >> first)) continue;
    if (!have_magic) {
      int version = 0;
      if (first != "forearm-hid-capture" || !(words >> version))
        throw bad("not a forearm HID capture (expected 'forearm-hid-capture 1')");
      if (version != kCaptureVersion)
        throw bad("capture version " + std::to_string(version) + " is not supported (expected 1)");
      have_magic = true;
      continue;
    }
    if (first == "device") {
      std::string ids, serial;
      if (!(words >> ids >> serial)) throw bad("expected 'device VID:PID SERIAL [PRODUCT]'");
      const size_t colon = ids.find(':');
      if (colon == std::string::npos ||
          !parse_hex16(ids.substr(0, colon), capture.device.vendor_id) ||
          !parse_hex16(ids.substr(colon + 1), capture.device.product_id)) {
        throw bad("'" + ids + "' is not VID:PID in hex");
      }
      capture.device.serial = serial == "-" ? "" : serial;
      std::string product;
      std::getline(words >> std::ws, product);
      while (!product.empty() && (product.back() == ' ' || product.back() == '\r'))
        product.pop_back();
      capture.device.product = product;
      capture.device.path = path;
      have_device = true;
      continue;
    }
    if (first.size() != 1 || (first[0] != 'F' && first[0] != 'I' && first[0] != 'D')) {
      throw bad("unknown record '" + first + "' (expected F, I or D)");
    }
    if (!have_device) throw bad("a record before the 'device' line");
    CaptureRecord r;
    r.kind = first[0];
    if (!(words >> r.host_us) || r.host_us < 0)
      throw bad("expected a host time in µs after '" + first + "'");
    if (r.host_us < last_us)
      throw bad("host time " + std::to_string(r.host_us) + " goes back (previous " +
                std::to_string(last_us) + ")");
    last_us = r.host_us;
    std::string byte;
    while (words >> byte) {
      uint16_t v = 0;
      if (byte.size() > 2 || !parse_hex16(byte, v)) throw bad("'" + byte + "' is not a hex byte");
      r.bytes.push_back(uint8_t(v));
    }
    if (r.kind == 'D' && !r.bytes.empty()) throw bad("a 'D' record has no bytes");
    if (r.kind != 'D' && r.bytes.empty()) throw bad("an '" + first + "' record without bytes");
    capture.records.push_back(std::move(r));
  }
  if (!have_magic) throw std::runtime_error("HID capture '" + path + "' is empty");
  if (!have_device) throw std::runtime_error("HID capture '" + path + "' has no 'device' line");
  return capture;
}

void write_capture(const std::string& path, const Capture& capture) {
  CaptureWriter w(path);
  w.write_device(capture.device);
  for (const CaptureRecord& r : capture.records) w.write(r);
}

CaptureWriter::CaptureWriter(const std::string& path)
    : path_(path), file_(std::fopen(path.c_str(), "w")) {
  if (file_ == nullptr)
    throw std::runtime_error("cannot write the HID capture '" + path +
                             "': " + std::strerror(errno));
  std::fprintf(file_, "forearm-hid-capture %d\n", kCaptureVersion);
}

CaptureWriter::~CaptureWriter() {
  if (file_ != nullptr) std::fclose(file_);
}

void CaptureWriter::write_device(const DeviceInfo& device) {
  std::fprintf(file_, "%s\n", device_line(device).c_str());
  std::fflush(file_);
}

void CaptureWriter::write(const CaptureRecord& record) {
  std::fprintf(file_, "%s\n", record_line(record).c_str());
  if (record.kind != 'I' || record.host_us - last_flush_us_ > 200000) {
    std::fflush(file_);
    last_flush_us_ = record.host_us;
  }
}

}  // namespace forearm::hid

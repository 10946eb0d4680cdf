#pragma once
// The two framings of the serial link (docs/serial_protocol.md): binary frames of a forearm board
// (COBS with a CRC-16/CCITT-FALSE, carrying the same 30-byte samples and 64-byte configuration as
// the HID reports), and text lines of a hobby board that prints "t_us,gx,gy,gz,ax,ay,az".
//
// Pure, no I/O. The decoders take bytes in whatever pieces the port delivers and resynchronise at
// the next delimiter after anything they cannot use, so garbage, a cut or a flipped byte costs the
// frame (or line) it hit, counted, and nothing after it.

#include "acquisition/hid_report.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace forearm::serial {

// Frame types: the first payload byte.
inline constexpr uint8_t kSampleFrame = 0x01;
inline constexpr uint8_t kInfoFrame = hid::kFeatureReportId;  // the feature report itself, 64 bytes
inline constexpr uint8_t kInfoRequest = 0x03;                 // host to board
inline constexpr size_t kSampleFramePayload =
    3 + hid::kSampleSize;                         // type, version, report flags, sample
inline constexpr size_t kInfoRequestPayload = 2;  // type, version
// The payload length of a frame type, CRC excluded; 0 for a type this host does not know (such
// frames pass the decoder on their CRC alone, for the source to count).
size_t payload_size(uint8_t type);
// Longest COBS-encoded frame the decoder keeps; anything longer between two delimiters is garbage.
inline constexpr size_t kMaxEncodedFrame = 128;

// CRC-16/CCITT-FALSE: polynomial 0x1021, initial value 0xFFFF, no reflection, no final XOR.
// "123456789" gives 0x29B1.
uint16_t crc16_ccitt_false(const uint8_t* data, size_t size);

// Consistent overhead byte stuffing: no 0x00 in the output, one byte of overhead per 254 bytes.
std::vector<uint8_t> cobs_encode(const uint8_t* data, size_t size);
// False (and `out` unspecified) when the bytes are not a COBS encoding: a 0x00, or a code byte
// pointing past the end.
bool cobs_decode(const uint8_t* data, size_t size, std::vector<uint8_t>& out);

// What goes on the wire: 0x00, COBS(payload, CRC high byte, CRC low byte), 0x00.
std::vector<uint8_t> encode_frame(const std::vector<uint8_t>& payload);

// Payloads.
std::vector<uint8_t> sample_payload(const hid::RawSample& sample, uint8_t report_flags = 0);
std::vector<uint8_t> info_payload(const hid::DeviceConfig& config);
std::vector<uint8_t> info_request_payload();

struct SampleFrame {
  uint8_t report_flags = 0;  // hid::kFifoOverflow
  hid::RawSample sample;
};
// A sample frame's payload, checked as an input report's sample is (hid_report's rules).
hid::Parsed<SampleFrame> parse_sample_payload(const std::vector<uint8_t>& payload,
                                              const hid::DeviceConfig& config);
// An info frame's payload is a feature report: hid::parse_feature_report reads it.

struct FrameStats {
  int64_t frames = 0;   // payloads that passed COBS and the CRC
  int64_t corrupt = 0;  // stretches between delimiters that did not
  std::string last_corrupt;
};

class FrameDecoder {
 public:
  // Appends the payloads (CRC removed) of the frames completed by these bytes.
  void feed(const uint8_t* data, size_t size, std::vector<std::vector<uint8_t>>& payloads);
  // Forgets a half-received frame (after reopening the port).
  void reset();
  const FrameStats& stats() const { return stats_; }

 private:
  void finish(std::vector<std::vector<uint8_t>>& payloads);

  std::vector<uint8_t> chunk_;
  size_t dropped_ = 0;  // bytes beyond kMaxEncodedFrame in the current stretch
  std::vector<uint8_t> decoded_;
  FrameStats stats_;
};

// Text mode: splits bytes into lines at '\n' (a '\r' before it is dropped). A line longer than
// kMaxLine is dropped whole and counted in overlong().
class LineSplitter {
 public:
  static constexpr size_t kMaxLine = 512;
  void feed(const uint8_t* data, size_t size, std::vector<std::string>& lines);
  void reset();
  int64_t overlong() const { return overlong_; }

 private:
  std::string line_;
  bool too_long_ = false;
  int64_t overlong_ = 0;
};

// One CSV line of `fields` numbers separated by commas (spaces around them allowed); false with
// the reason otherwise. `values` gets the numbers.
bool parse_csv_line(const std::string& line, size_t fields, std::vector<double>& values,
                    std::string& why);

}  // namespace forearm::serial

#pragma once
// The forearm IMU board's HID reports (docs/hid_protocol.md, protocol version 1) as plain
// structs: parsing bytes into them, encoding them into bytes (what the firmware sends; the replay
// tests and fake devices use it), and converting raw counts into SI units.
//
// Pure functions, no I/O and no bus. The parsers accept any byte string at all and answer either a
// value or an error with a reason; they never read past `size`, so a truncated or garbage report
// from a flaky cable costs one counted, skipped report and nothing else.

#include "common/quaternion.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace forearm::hid {

inline constexpr uint16_t kVendorId = 0x1209;  // pid.codes test VID
inline constexpr uint16_t kProductId = 0xA055;
inline constexpr uint8_t kProtocolVersion = 1;
inline constexpr uint8_t kInputReportId = 0x01;
inline constexpr uint8_t kFeatureReportId = 0x02;
inline constexpr size_t kReportSize = 64;  // both reports, report id included
inline constexpr size_t kSampleSize = 30;
inline constexpr size_t kSampleOffset = 4;  // first sample; the second follows at 34
inline constexpr int kMaxSamplesPerReport = 2;
inline constexpr size_t kSerialSize = 32;            // NUL-padded, so at most 31 characters
inline constexpr double kStandardGravity = 9.80665;  // the unit "g" of the accelerometer ranges

// Sample flag bits (byte 25 of a sample).
inline constexpr uint8_t kGyroSaturated = 1u << 0;
inline constexpr uint8_t kAccelSaturated = 1u << 1;
inline constexpr uint8_t kMagValid = 1u << 2;
inline constexpr uint8_t kTemperatureValid = 1u << 3;
inline constexpr uint8_t kEmg0Valid = 1u << 4;
inline constexpr uint8_t kEmg1Valid = 1u << 5;
// Report flag bits (byte 3 of an input report).
inline constexpr uint8_t kFifoOverflow = 1u << 0;

using Report = std::array<uint8_t, kReportSize>;

// One sample exactly as the board sends it.
struct RawSample {
  uint16_t counter = 0;
  uint32_t timestamp_us = 0;
  std::array<int16_t, 3> gyro{};
  std::array<int16_t, 3> accel{};
  std::array<int16_t, 3> mag{};  // 1/16 µT
  int8_t temperature = 0;        // 0.5 K per count, 0 = 23 °C
  uint8_t flags = 0;
  std::array<uint16_t, 2> emg{};
};

struct InputReport {
  uint8_t version = kProtocolVersion;
  uint8_t report_flags = 0;
  std::vector<RawSample> samples;  // 1 or 2 when parsed
};

// The board's configuration (feature report 0x02).
struct DeviceConfig {
  uint8_t version = kProtocolVersion;
  uint16_t gyro_range_dps = 2000;
  uint8_t accel_range_g = 2;
  uint8_t gyro_bits = 16;
  uint8_t accel_bits = 12;
  uint8_t samples_per_report = 2;
  uint16_t odr_hz = 1000;
  uint8_t firmware_major = 1;
  uint8_t firmware_minor = 0;
  uint32_t emg_lsb_nv = 0;
  uint8_t emg_channels = 0;
  std::string serial;
};

enum class ParseError {
  kNone,
  kWrongLength,
  kWrongReportId,
  kWrongVersion,
  kBadSampleCount,
  kValueOutOfRange,  // a count beyond its resolution
  kBadConfig,        // a feature report field outside the protocol's values
};

template <typename T>
struct Parsed {
  T value{};
  ParseError error = ParseError::kNone;
  std::string reason;  // for people: what was wrong, with the offending value
  bool ok() const { return error == ParseError::kNone; }
};

// Feature report: any bytes in, a validated configuration or the reason it is unusable.
Parsed<DeviceConfig> parse_feature_report(const uint8_t* data, size_t size);
// Input report, checked against the configuration's resolutions.
Parsed<InputReport> parse_input_report(const uint8_t* data, size_t size,
                                       const DeviceConfig& config);

// What the firmware sends. No validation: tests encode bad values on purpose. Samples beyond
// kMaxSamplesPerReport are not written, but the count byte says how many there were.
Report encode_feature_report(const DeviceConfig& config);
Report encode_input_report(const InputReport& report);

// One sample's kSampleSize bytes, the same in an input report and in a serial sample frame
// (docs/serial_protocol.md). decode_sample reads exactly kSampleSize bytes at `p`.
RawSample decode_sample(const uint8_t* p);
void encode_sample(uint8_t* p, const RawSample& sample);
// The first count outside its resolution, named for people ("gyro x count … exceeds 12 bits"), or
// empty when the sample fits the configuration.
std::string sample_out_of_range(const RawSample& sample, const DeviceConfig& config);

// One sample in SI units (docs/hid_protocol.md "Counts to SI").
struct SiSample {
  Vec3 gyro_rad_s = Vec3::Zero();
  Vec3 accel_m_s2 = Vec3::Zero();
  Vec3 mag_ut = Vec3::Zero();
  bool mag_valid = false;
  double temperature_c = 0.0;  // NaN when not valid
  bool gyro_saturated = false;
  bool accel_saturated = false;
  std::vector<double>
      emg_v;  // one value per fitted channel, NaN where invalid; empty when none is valid
};

SiSample to_si(const RawSample& raw, const DeviceConfig& config);

// Full scale in SI, for checks: |ω| ≤ gyro_full_scale_rad_s, |a| ≤ accel_full_scale_m_s2 per axis.
double gyro_full_scale_rad_s(const DeviceConfig& config);
double accel_full_scale_m_s2(const DeviceConfig& config);

}  // namespace forearm::hid

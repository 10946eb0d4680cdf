#include "acquisition/hid_report.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

namespace forearm::hid {
namespace {

// Little-endian field access. Callers check the length first; these never see a short buffer.
uint16_t get_u16(const uint8_t* p) { return uint16_t(p[0] | (p[1] << 8)); }
uint32_t get_u32(const uint8_t* p) {
  return uint32_t(p[0]) | (uint32_t(p[1]) << 8) | (uint32_t(p[2]) << 16) | (uint32_t(p[3]) << 24);
}
int16_t get_i16(const uint8_t* p) { return int16_t(get_u16(p)); }
void put_u16(uint8_t* p, uint16_t v) {
  p[0] = uint8_t(v);
  p[1] = uint8_t(v >> 8);
}
void put_u32(uint8_t* p, uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = uint8_t(v >> (8 * i));
}

std::string hex_byte(unsigned v) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%02X", v & 0xFFu);
  return buf;
}

template <typename T>
Parsed<T> fail(ParseError error, std::string reason) {
  Parsed<T> p;
  p.error = error;
  p.reason = std::move(reason);
  return p;
}

// Smallest and largest count of a `bits`-bit two's complement value.
int32_t min_count(int bits) { return -(int32_t(1) << (bits - 1)); }
int32_t max_count(int bits) { return (int32_t(1) << (bits - 1)) - 1; }

bool is_gyro_range(unsigned r) {
  return r == 125 || r == 250 || r == 500 || r == 1000 || r == 2000;
}
bool is_accel_range(unsigned r) { return r == 2 || r == 4 || r == 8 || r == 16; }

// Both reports start with id and version; one check, one wording.
template <typename T>
bool check_header(const uint8_t* data, size_t size, uint8_t id, const char* what, Parsed<T>& out) {
  if (data == nullptr || size != kReportSize) {
    out = fail<T>(ParseError::kWrongLength, std::string(what) + " is " +
                                                std::to_string(data ? size : 0) +
                                                " bytes, expected " + std::to_string(kReportSize));
    return false;
  }
  if (data[0] != id) {
    out = fail<T>(ParseError::kWrongReportId, std::string(what) + " has report id " +
                                                  hex_byte(data[0]) + ", expected " + hex_byte(id));
    return false;
  }
  if (data[1] != kProtocolVersion) {
    out = fail<T>(ParseError::kWrongVersion,
                  std::string(what) + " has protocol version " + std::to_string(data[1]) +
                      "; this driver speaks version " + std::to_string(kProtocolVersion));
    return false;
  }
  return true;
}

}  // namespace

RawSample decode_sample(const uint8_t* p) {
  RawSample s;
  s.counter = get_u16(p + 0);
  s.timestamp_us = get_u32(p + 2);
  for (int i = 0; i < 3; ++i) {
    s.gyro[i] = get_i16(p + 6 + 2 * i);
    s.accel[i] = get_i16(p + 12 + 2 * i);
    s.mag[i] = get_i16(p + 18 + 2 * i);
  }
  s.temperature = int8_t(p[24]);
  s.flags = p[25];
  s.emg[0] = get_u16(p + 26);
  s.emg[1] = get_u16(p + 28);
  return s;
}

void encode_sample(uint8_t* p, const RawSample& s) {
  put_u16(p + 0, s.counter);
  put_u32(p + 2, s.timestamp_us);
  for (int i = 0; i < 3; ++i) {
    put_u16(p + 6 + 2 * i, uint16_t(s.gyro[i]));
    put_u16(p + 12 + 2 * i, uint16_t(s.accel[i]));
    put_u16(p + 18 + 2 * i, uint16_t(s.mag[i]));
  }
  p[24] = uint8_t(s.temperature);
  p[25] = s.flags;
  put_u16(p + 26, s.emg[0]);
  put_u16(p + 28, s.emg[1]);
}

std::string sample_out_of_range(const RawSample& s, const DeviceConfig& c) {
  const char* axes = "xyz";
  for (int i = 0; i < 3; ++i) {
    if (s.gyro[i] < min_count(c.gyro_bits) || s.gyro[i] > max_count(c.gyro_bits)) {
      return std::string("gyro ") + axes[i] + " count " + std::to_string(s.gyro[i]) + " exceeds " +
             std::to_string(c.gyro_bits) + " bits";
    }
    if (s.accel[i] < min_count(c.accel_bits) || s.accel[i] > max_count(c.accel_bits)) {
      return std::string("accelerometer ") + axes[i] + " count " + std::to_string(s.accel[i]) +
             " exceeds " + std::to_string(c.accel_bits) + " bits";
    }
  }
  return {};
}

Parsed<DeviceConfig> parse_feature_report(const uint8_t* data, size_t size) {
  Parsed<DeviceConfig> out;
  if (!check_header(data, size, kFeatureReportId, "feature report", out)) return out;
  DeviceConfig& c = out.value;
  c.version = data[1];
  c.gyro_range_dps = get_u16(data + 2);
  c.accel_range_g = data[4];
  c.gyro_bits = data[5];
  c.accel_bits = data[6];
  c.samples_per_report = data[7];
  c.odr_hz = get_u16(data + 8);
  c.firmware_major = data[10];
  c.firmware_minor = data[11];
  c.emg_lsb_nv = get_u32(data + 12);
  c.emg_channels = data[16];
  const auto bad = [](const std::string& what) {
    return fail<DeviceConfig>(ParseError::kBadConfig, "feature report: " + what);
  };
  if (!is_gyro_range(c.gyro_range_dps)) {
    return bad("gyro range " + std::to_string(c.gyro_range_dps) +
               " deg/s is not one of 125, 250, 500, 1000, 2000");
  }
  if (!is_accel_range(c.accel_range_g)) {
    return bad("accelerometer range " + std::to_string(c.accel_range_g) +
               " g is not one of 2, 4, 8, 16");
  }
  if (c.gyro_bits < 8 || c.gyro_bits > 16)
    return bad("gyro resolution " + std::to_string(c.gyro_bits) + " bits is not 8..16");
  if (c.accel_bits < 8 || c.accel_bits > 16) {
    return bad("accelerometer resolution " + std::to_string(c.accel_bits) + " bits is not 8..16");
  }
  if (c.samples_per_report < 1 || c.samples_per_report > kMaxSamplesPerReport) {
    return bad("samples per report " + std::to_string(c.samples_per_report) + " is not 1..2");
  }
  if (c.odr_hz < 1 || c.odr_hz > 2000)
    return bad("output data rate " + std::to_string(c.odr_hz) + " Hz is not 1..2000");
  if (c.emg_channels > 2)
    return bad("EMG channels " + std::to_string(c.emg_channels) + " is not 0..2");
  // Serial: printable ASCII up to the first NUL, which must come within the field.
  const uint8_t* serial = data + 20;
  size_t n = 0;
  while (n < kSerialSize && serial[n] != 0) {
    if (serial[n] < 0x20 || serial[n] > 0x7E) {
      return bad("serial number byte " + std::to_string(n) + " is " + hex_byte(serial[n]) +
                 ", not printable ASCII");
    }
    ++n;
  }
  if (n == kSerialSize) return bad("serial number is not NUL-terminated within 32 bytes");
  c.serial.assign(reinterpret_cast<const char*>(serial), n);
  return out;
}

Parsed<InputReport> parse_input_report(const uint8_t* data, size_t size,
                                       const DeviceConfig& config) {
  Parsed<InputReport> out;
  if (!check_header(data, size, kInputReportId, "input report", out)) return out;
  const int n = data[2];
  if (n < 1 || n > kMaxSamplesPerReport) {
    return fail<InputReport>(ParseError::kBadSampleCount,
                             "input report says " + std::to_string(n) + " samples, expected 1..2");
  }
  out.value.version = data[1];
  out.value.report_flags = data[3];
  out.value.samples.reserve(size_t(n));
  for (int i = 0; i < n; ++i) {
    RawSample s = decode_sample(data + kSampleOffset + size_t(i) * kSampleSize);
    const std::string why = sample_out_of_range(s, config);
    if (!why.empty()) {
      return fail<InputReport>(ParseError::kValueOutOfRange,
                               "input report sample " + std::to_string(i) + ": " + why);
    }
    out.value.samples.push_back(s);
  }
  return out;
}

Report encode_feature_report(const DeviceConfig& c) {
  Report r{};
  r[0] = kFeatureReportId;
  r[1] = c.version;
  put_u16(&r[2], c.gyro_range_dps);
  r[4] = c.accel_range_g;
  r[5] = c.gyro_bits;
  r[6] = c.accel_bits;
  r[7] = c.samples_per_report;
  put_u16(&r[8], c.odr_hz);
  r[10] = c.firmware_major;
  r[11] = c.firmware_minor;
  put_u32(&r[12], c.emg_lsb_nv);
  r[16] = c.emg_channels;
  for (size_t i = 0; i < c.serial.size() && i < kSerialSize; ++i) r[20 + i] = uint8_t(c.serial[i]);
  return r;
}

Report encode_input_report(const InputReport& report) {
  Report r{};
  r[0] = kInputReportId;
  r[1] = report.version;
  r[2] = uint8_t(report.samples.size());
  r[3] = report.report_flags;
  for (size_t i = 0; i < report.samples.size() && i < size_t(kMaxSamplesPerReport); ++i) {
    encode_sample(&r[kSampleOffset + i * kSampleSize], report.samples[i]);
  }
  return r;
}

double gyro_full_scale_rad_s(const DeviceConfig& c) {
  return double(c.gyro_range_dps) * kPi / 180.0;
}
double accel_full_scale_m_s2(const DeviceConfig& c) {
  return double(c.accel_range_g) * kStandardGravity;
}

SiSample to_si(const RawSample& raw, const DeviceConfig& c) {
  SiSample s;
  // Datasheet scaling: full range over half the count span (e.g. 2000 deg/s / 32768 per count).
  const double gyro_per_count = gyro_full_scale_rad_s(c) / double(int32_t(1) << (c.gyro_bits - 1));
  const double accel_per_count =
      accel_full_scale_m_s2(c) / double(int32_t(1) << (c.accel_bits - 1));
  bool gyro_at_limit = false, accel_at_limit = false;
  for (int i = 0; i < 3; ++i) {
    s.gyro_rad_s[i] = raw.gyro[i] * gyro_per_count;
    s.accel_m_s2[i] = raw.accel[i] * accel_per_count;
    s.mag_ut[i] = raw.mag[i] / 16.0;
    gyro_at_limit |= raw.gyro[i] <= min_count(c.gyro_bits) || raw.gyro[i] >= max_count(c.gyro_bits);
    accel_at_limit |=
        raw.accel[i] <= min_count(c.accel_bits) || raw.accel[i] >= max_count(c.accel_bits);
  }
  // A count at the end of the range is clipped whether or not the firmware noticed.
  s.gyro_saturated = (raw.flags & kGyroSaturated) || gyro_at_limit;
  s.accel_saturated = (raw.flags & kAccelSaturated) || accel_at_limit;
  s.mag_valid = raw.flags & kMagValid;
  s.temperature_c = (raw.flags & kTemperatureValid) ? 23.0 + 0.5 * raw.temperature
                                                    : std::numeric_limits<double>::quiet_NaN();
  const uint8_t valid_bits[2] = {kEmg0Valid, kEmg1Valid};
  // Per channel: an electrode that is off (its valid bit clear) must not take the other's
  // reading with it; its value is NaN. Nothing when no channel was measured at all.
  bool any_valid = false;
  for (int i = 0; i < c.emg_channels && i < 2; ++i) {
    const bool valid = (raw.flags & valid_bits[i]) != 0;
    any_valid |= valid;
    s.emg_v.push_back(valid ? double(raw.emg[i]) * double(c.emg_lsb_nv) * 1e-9
                            : std::numeric_limits<double>::quiet_NaN());
  }
  if (!any_valid) s.emg_v.clear();
  return s;
}

}  // namespace forearm::hid

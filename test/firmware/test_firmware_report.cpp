// The firmware's report encoder (firmware/protocol/forearm_hid_report.c) against the host's
// parser (src/acquisition/hid_report.*, the reference): every field and every flag survives the
// round trip, and both encoders write the same bytes.
#include "../firmware/protocol/forearm_hid_report.h"
#include "acquisition/hid_report.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

namespace forearm {
namespace {

hid::DeviceConfig host_config() {
  hid::DeviceConfig c;
  c.gyro_range_dps = 2000;
  c.accel_range_g = 4;
  c.gyro_bits = 16;
  c.accel_bits = 12;
  c.samples_per_report = 2;
  c.odr_hz = 1000;
  c.emg_channels = 2;
  c.emg_lsb_nv = 4882813;
  return c;
}

fa_sample sample_with(uint16_t counter, uint32_t t, int16_t g0, int16_t a0, uint8_t flags) {
  fa_sample s{};
  s.counter = counter;
  s.timestamp_us = t;
  s.gyro[0] = g0;
  s.gyro[1] = int16_t(-g0 / 2);
  s.gyro[2] = 12345;
  s.accel[0] = a0;
  s.accel[1] = -2048;
  s.accel[2] = 2047;
  s.mag[0] = -32768;
  s.mag[1] = 32767;
  s.mag[2] = -5;
  s.temperature = -128;
  s.flags = flags;
  s.emg[0] = 65535;
  s.emg[1] = 1;
  return s;
}

hid::RawSample to_host(const fa_sample& s) {
  hid::RawSample r;
  r.counter = s.counter;
  r.timestamp_us = s.timestamp_us;
  for (int i = 0; i < 3; ++i) {
    r.gyro[i] = s.gyro[i];
    r.accel[i] = s.accel[i];
    r.mag[i] = s.mag[i];
  }
  r.temperature = s.temperature;
  r.flags = s.flags;
  r.emg = {s.emg[0], s.emg[1]};
  return r;
}

void expect_same(const fa_sample& want, const hid::RawSample& got) {
  EXPECT_EQ(got.counter, want.counter);
  EXPECT_EQ(got.timestamp_us, want.timestamp_us);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(got.gyro[i], want.gyro[i]) << "gyro " << i;
    EXPECT_EQ(got.accel[i], want.accel[i]) << "accel " << i;
    EXPECT_EQ(got.mag[i], want.mag[i]) << "mag " << i;
  }
  EXPECT_EQ(got.temperature, want.temperature);
  EXPECT_EQ(got.flags, want.flags);
  EXPECT_EQ(got.emg[0], want.emg[0]);
  EXPECT_EQ(got.emg[1], want.emg[1]);
}

TEST(FirmwareReport, TwoSamplesRoundTripThroughTheHostParser) {
  const fa_sample s[2] = {sample_with(65535, 0xFFFFFFFFu, -32768, -1, 0x3F),
                          sample_with(0, 0, 32767, 1, 0x00)};
  uint8_t bytes[FA_REPORT_SIZE];
  fa_encode_input_report(bytes, s, 2, FA_FIFO_OVERFLOW);
  const auto parsed = hid::parse_input_report(bytes, sizeof bytes, host_config());
  ASSERT_TRUE(parsed.ok()) << parsed.reason;
  EXPECT_EQ(parsed.value.version, hid::kProtocolVersion);
  EXPECT_EQ(parsed.value.report_flags, hid::kFifoOverflow);
  ASSERT_EQ(parsed.value.samples.size(), 2u);
  expect_same(s[0], parsed.value.samples[0]);
  expect_same(s[1], parsed.value.samples[1]);
}

TEST(FirmwareReport, OneSampleLeavesTheSecondSlotZero) {
  const fa_sample s = sample_with(7, 123456, 100, 200, FA_TEMPERATURE_VALID);
  uint8_t bytes[FA_REPORT_SIZE];
  std::memset(bytes, 0xAA, sizeof bytes);
  fa_encode_input_report(bytes, &s, 1, 0);
  EXPECT_EQ(bytes[0], 0x01);
  EXPECT_EQ(bytes[1], 1);
  EXPECT_EQ(bytes[2], 1);
  EXPECT_EQ(bytes[3], 0);
  for (size_t i = 34; i < 64; ++i) EXPECT_EQ(bytes[i], 0) << "byte " << i;
  const auto parsed = hid::parse_input_report(bytes, sizeof bytes, host_config());
  ASSERT_TRUE(parsed.ok()) << parsed.reason;
  ASSERT_EQ(parsed.value.samples.size(), 1u);
  expect_same(s, parsed.value.samples[0]);
}

TEST(FirmwareReport, EveryFlagReachesTheHostOnItsOwn) {
  const hid::DeviceConfig config = host_config();
  // Counts away from the range ends, so saturation is only what the flag says.
  for (int bit = 0; bit < 6; ++bit) {
    fa_sample s = sample_with(1, 1, 10, 10, uint8_t(1u << bit));
    s.accel[1] = 0;
    s.accel[2] = 0;
    uint8_t bytes[FA_REPORT_SIZE];
    fa_encode_input_report(bytes, &s, 1, 0);
    const auto parsed = hid::parse_input_report(bytes, sizeof bytes, config);
    ASSERT_TRUE(parsed.ok()) << parsed.reason;
    const hid::SiSample si = hid::to_si(parsed.value.samples[0], config);
    EXPECT_EQ(si.gyro_saturated, bit == 0) << bit;
    EXPECT_EQ(si.accel_saturated, bit == 1) << bit;
    EXPECT_EQ(si.mag_valid, bit == 2) << bit;
    EXPECT_EQ(!std::isnan(si.temperature_c), bit == 3) << bit;
    const uint8_t host_bits[6] = {hid::kGyroSaturated,    hid::kAccelSaturated, hid::kMagValid,
                                  hid::kTemperatureValid, hid::kEmg0Valid,      hid::kEmg1Valid};
    EXPECT_EQ(parsed.value.samples[0].flags, host_bits[bit]);
  }
  // The report flag on its own.
  fa_sample s = sample_with(1, 1, 10, 10, 0);
  uint8_t bytes[FA_REPORT_SIZE];
  fa_encode_input_report(bytes, &s, 1, FA_FIFO_OVERFLOW);
  EXPECT_EQ(hid::parse_input_report(bytes, sizeof bytes, config).value.report_flags,
            hid::kFifoOverflow);
  fa_encode_input_report(bytes, &s, 1, 0);
  EXPECT_EQ(hid::parse_input_report(bytes, sizeof bytes, config).value.report_flags, 0);
}

TEST(FirmwareReport, RandomSamplesEncodeToTheHostEncodersBytes) {
  std::mt19937 rng(14);
  std::uniform_int_distribution<int> i16(-32768, 32767), i12(-2048, 2047), i8(-128, 127),
      u16(0, 65535), u8(0, 255), n(1, 2);
  std::uniform_int_distribution<uint32_t> u32;
  for (int trial = 0; trial < 2000; ++trial) {
    fa_sample s[2];
    hid::InputReport host;
    const int count = n(rng);
    host.report_flags = uint8_t(u8(rng));
    for (int k = 0; k < count; ++k) {
      s[k].counter = uint16_t(u16(rng));
      s[k].timestamp_us = u32(rng);
      for (int i = 0; i < 3; ++i) {
        s[k].gyro[i] = int16_t(i16(rng));
        s[k].accel[i] = int16_t(i12(rng));
        s[k].mag[i] = int16_t(i16(rng));
      }
      s[k].temperature = int8_t(i8(rng));
      s[k].flags = uint8_t(u8(rng) & 0x3F);
      s[k].emg[0] = uint16_t(u16(rng));
      s[k].emg[1] = uint16_t(u16(rng));
      host.samples.push_back(to_host(s[k]));
    }
    uint8_t bytes[FA_REPORT_SIZE];
    fa_encode_input_report(bytes, s, uint8_t(count), host.report_flags);
    const hid::Report reference = hid::encode_input_report(host);
    ASSERT_EQ(0, std::memcmp(bytes, reference.data(), FA_REPORT_SIZE)) << "trial " << trial;
    const auto parsed = hid::parse_input_report(bytes, sizeof bytes, host_config());
    ASSERT_TRUE(parsed.ok()) << parsed.reason;
    ASSERT_EQ(parsed.value.samples.size(), size_t(count));
    for (int k = 0; k < count; ++k) expect_same(s[k], parsed.value.samples[k]);
  }
}

fa_config firmware_config() {
  fa_config c{};
  c.gyro_range_dps = 1000;
  c.accel_range_g = 16;
  c.gyro_bits = 16;
  c.accel_bits = 12;
  c.samples_per_report = 2;
  c.odr_hz = 400;
  c.firmware_major = 1;
  c.firmware_minor = 7;
  c.emg_lsb_nv = 4882813;
  c.emg_channels = 2;
  std::strcpy(c.serial, "FA055-0123ABCD");
  return c;
}

TEST(FirmwareReport, FeatureReportRoundTripsEveryField) {
  const fa_config c = firmware_config();
  uint8_t bytes[FA_REPORT_SIZE];
  fa_encode_feature_report(bytes, &c);
  const auto parsed = hid::parse_feature_report(bytes, sizeof bytes);
  ASSERT_TRUE(parsed.ok()) << parsed.reason;
  const hid::DeviceConfig& h = parsed.value;
  EXPECT_EQ(h.version, 1);
  EXPECT_EQ(h.gyro_range_dps, 1000);
  EXPECT_EQ(h.accel_range_g, 16);
  EXPECT_EQ(h.gyro_bits, 16);
  EXPECT_EQ(h.accel_bits, 12);
  EXPECT_EQ(h.samples_per_report, 2);
  EXPECT_EQ(h.odr_hz, 400);
  EXPECT_EQ(h.firmware_major, 1);
  EXPECT_EQ(h.firmware_minor, 7);
  EXPECT_EQ(h.emg_lsb_nv, 4882813u);
  EXPECT_EQ(h.emg_channels, 2);
  EXPECT_EQ(h.serial, "FA055-0123ABCD");
  // Reserved bytes 17..19 and 52..63 are zero, as the host's own encoder writes them.
  EXPECT_EQ(0, std::memcmp(bytes, hid::encode_feature_report(h).data(), FA_REPORT_SIZE));
}

TEST(FirmwareReport, FeatureReportOfEveryRangeAndRateIsAccepted) {
  fa_config c = firmware_config();
  for (uint16_t g : {125, 250, 500, 1000, 2000}) {
    for (uint8_t a : {2, 4, 8, 16}) {
      for (uint16_t odr : {100, 200, 400, 1000}) {
        c.gyro_range_dps = g;
        c.accel_range_g = a;
        c.odr_hz = odr;
        uint8_t bytes[FA_REPORT_SIZE];
        fa_encode_feature_report(bytes, &c);
        const auto parsed = hid::parse_feature_report(bytes, sizeof bytes);
        ASSERT_TRUE(parsed.ok()) << parsed.reason;
        EXPECT_EQ(parsed.value.gyro_range_dps, g);
        EXPECT_EQ(parsed.value.accel_range_g, a);
        EXPECT_EQ(parsed.value.odr_hz, odr);
      }
    }
  }
}

TEST(FirmwareReport, LongestSerialKeepsItsTerminatingNul) {
  fa_config c = firmware_config();
  std::memset(c.serial, 'S', sizeof c.serial);  // 32 characters and no NUL at all
  uint8_t bytes[FA_REPORT_SIZE];
  fa_encode_feature_report(bytes, &c);
  const auto parsed = hid::parse_feature_report(bytes, sizeof bytes);
  ASSERT_TRUE(parsed.ok()) << parsed.reason;
  EXPECT_EQ(parsed.value.serial, std::string(31, 'S'));
}

TEST(FirmwareReport, NoEmgMeansNoEmgValues) {
  fa_config c = firmware_config();
  c.emg_channels = 0;
  c.emg_lsb_nv = 0;
  uint8_t bytes[FA_REPORT_SIZE];
  fa_encode_feature_report(bytes, &c);
  const auto config = hid::parse_feature_report(bytes, sizeof bytes);
  ASSERT_TRUE(config.ok()) << config.reason;
  fa_sample s = sample_with(3, 3, 0, 0, FA_TEMPERATURE_VALID);
  s.accel[1] = s.accel[2] = 0;
  fa_encode_input_report(bytes, &s, 1, 0);
  const auto parsed = hid::parse_input_report(bytes, sizeof bytes, config.value);
  ASSERT_TRUE(parsed.ok()) << parsed.reason;
  EXPECT_TRUE(hid::to_si(parsed.value.samples[0], config.value).emg_v.empty());
}

// The report descriptor, parsed item by item as a host's HID parser does (HID 1.11, 6.2.2):
// what the kernel makes of it is what hidraw hands to hidapi.
TEST(FirmwareReport, ReportDescriptorDeclaresTheProtocolsTwoReports) {
  struct Report {
    int id;
    int bits;
  };
  std::vector<Report> inputs, features;
  uint32_t usage_page = 0, report_size = 0, report_count = 0, report_id = 0;
  std::vector<uint32_t> usages;
  int depth = 0;
  bool application_usage_ok = false;
  size_t i = 0;
  const uint8_t* d = fa_report_descriptor;
  while (i < FA_REPORT_DESCRIPTOR_SIZE) {
    const uint8_t prefix = d[i];
    ASSERT_NE(prefix, 0xFE) << "long items are not used";
    const int size = (prefix & 3) == 3 ? 4 : (prefix & 3);
    ASSERT_LE(i + 1 + size, FA_REPORT_DESCRIPTOR_SIZE) << "item at " << i << " runs past the end";
    uint32_t v = 0;
    for (int k = 0; k < size; ++k) v |= uint32_t(d[i + 1 + k]) << (8 * k);
    const int type = (prefix >> 2) & 3, tag = prefix >> 4;
    if (type == 1) {  // global
      if (tag == 0) usage_page = v;
      if (tag == 7) report_size = v;
      if (tag == 8) report_id = v;
      if (tag == 9) report_count = v;
    } else if (type == 2) {  // local
      if (tag == 0) usages.push_back(v);
    } else if (type == 0) {  // main
      if (tag == 10) {
        ++depth;
        application_usage_ok = v == 1 && usage_page == 0xFF00 && usages == std::vector<uint32_t>{1};
      } else if (tag == 12) {
        --depth;
      } else if (tag == 8 || tag == 11) {
        (tag == 8 ? inputs : features).push_back({int(report_id), int(report_size * report_count)});
      } else {
        FAIL() << "unexpected main item tag " << tag << " at byte " << i;
      }
      usages.clear();
    } else {
      FAIL() << "reserved item type at byte " << i;
    }
    i += 1 + size;
  }
  EXPECT_EQ(i, size_t(FA_REPORT_DESCRIPTOR_SIZE));
  EXPECT_EQ(depth, 0);
  EXPECT_TRUE(application_usage_ok) << "application collection of usage page 0xFF00, usage 0x01";
  ASSERT_EQ(inputs.size(), 1u);
  ASSERT_EQ(features.size(), 1u);
  // 63 data bytes after the id: 64 bytes per report, as hid_read and GET_REPORT return them.
  EXPECT_EQ(inputs[0].id, hid::kInputReportId);
  EXPECT_EQ(inputs[0].bits / 8 + 1, int(hid::kReportSize));
  EXPECT_EQ(features[0].id, hid::kFeatureReportId);
  EXPECT_EQ(features[0].bits / 8 + 1, int(hid::kReportSize));
}

}  // namespace
}  // namespace forearm

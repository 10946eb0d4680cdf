// The HID report parser and encoder (docs/hid_protocol.md) and the counter/clock unwrapping.
// Expected SI values come from the BMX055 datasheet's sensitivities written out as numbers
// (e.g. 16.4 LSB per deg/s at ±2000 deg/s, 0.98 mg per LSB at ±2 g), not from the code's formula.
#include "acquisition/hid_report.hpp"
#include "acquisition/hid_sample_clock.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace forearm;
using namespace forearm::hid;

namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

DeviceConfig config(uint16_t gyro_dps = 2000, uint8_t accel_g = 2) {
  DeviceConfig c;
  c.gyro_range_dps = gyro_dps;
  c.accel_range_g = accel_g;
  c.odr_hz = 1000;
  c.serial = "FA055-0001";
  c.emg_channels = 2;
  c.emg_lsb_nv = 805664;
  c.firmware_major = 1;
  c.firmware_minor = 7;
  return c;
}

RawSample sample(uint16_t counter, uint32_t t_us) {
  RawSample s;
  s.counter = counter;
  s.timestamp_us = t_us;
  s.gyro = {164, -1640, 32000};
  s.accel = {1024, -2000, 7};
  s.mag = {160, -32, 0};
  s.temperature = -46;
  s.flags = kTemperatureValid | kMagValid | kEmg0Valid | kEmg1Valid;
  s.emg = {1000, 4095};
  return s;
}

TEST(HidReport, FeatureReportRoundTripsEveryField) {
  DeviceConfig c = config(500, 8);
  c.gyro_bits = 16;
  c.accel_bits = 12;
  c.samples_per_report = 1;
  const Report bytes = encode_feature_report(c);
  EXPECT_EQ(bytes[0], 0x02);
  EXPECT_EQ(bytes[2], 0xF4);  // 500 little-endian
  EXPECT_EQ(bytes[3], 0x01);
  EXPECT_EQ(bytes[20], 'F');
  const auto p = parse_feature_report(bytes.data(), bytes.size());
  ASSERT_TRUE(p.ok()) << p.reason;
  EXPECT_EQ(p.value.gyro_range_dps, 500);
  EXPECT_EQ(p.value.accel_range_g, 8);
  EXPECT_EQ(p.value.gyro_bits, 16);
  EXPECT_EQ(p.value.accel_bits, 12);
  EXPECT_EQ(p.value.samples_per_report, 1);
  EXPECT_EQ(p.value.odr_hz, 1000);
  EXPECT_EQ(p.value.firmware_major, 1);
  EXPECT_EQ(p.value.firmware_minor, 7);
  EXPECT_EQ(p.value.emg_lsb_nv, 805664u);
  EXPECT_EQ(p.value.emg_channels, 2);
  EXPECT_EQ(p.value.serial, "FA055-0001");
}

TEST(HidReport, InputReportRoundTripsAtTheDocumentedOffsets) {
  InputReport in;
  in.samples = {sample(65535, 0xFFFFFF00u), sample(0, 0x10)};
  in.report_flags = kFifoOverflow;
  const Report bytes = encode_input_report(in);
  // Spot checks against the byte table: sample 1 starts at 34, its gyro x at 34 + 6.
  EXPECT_EQ(bytes[2], 2);
  EXPECT_EQ(bytes[3], kFifoOverflow);
  EXPECT_EQ(bytes[4], 0xFF);  // counter 65535
  EXPECT_EQ(bytes[5], 0xFF);
  EXPECT_EQ(bytes[4 + 6], 164);    // gyro x low byte
  EXPECT_EQ(bytes[34 + 2], 0x10);  // sample 1 timestamp, low byte
  EXPECT_EQ(int8_t(bytes[4 + 24]), -46);
  const auto p = parse_input_report(bytes.data(), bytes.size(), config());
  ASSERT_TRUE(p.ok()) << p.reason;
  ASSERT_EQ(p.value.samples.size(), 2u);
  EXPECT_EQ(p.value.report_flags, kFifoOverflow);
  for (size_t i = 0; i < 2; ++i) {
    const RawSample& a = in.samples[i];
    const RawSample& b = p.value.samples[i];
    EXPECT_EQ(a.counter, b.counter);
    EXPECT_EQ(a.timestamp_us, b.timestamp_us);
    EXPECT_EQ(a.gyro, b.gyro);
    EXPECT_EQ(a.accel, b.accel);
    EXPECT_EQ(a.mag, b.mag);
    EXPECT_EQ(a.temperature, b.temperature);
    EXPECT_EQ(a.flags, b.flags);
    EXPECT_EQ(a.emg, b.emg);
  }
}

TEST(HidReport, GyroCountsMatchTheDatasheetSensitivityAtEveryRange) {
  // BMX055 gyro sensitivity, LSB per deg/s (datasheet, typical): 16.4 … 262.4.
  const std::pair<uint16_t, double> table[] = {
      {2000, 16.4}, {1000, 32.8}, {500, 65.6}, {250, 131.2}, {125, 262.4}};
  for (const auto& [range, lsb_per_dps] : table) {
    RawSample s;
    s.gyro = {10000, -10000, 0};
    const SiSample si = to_si(s, config(range));
    const double expected = 10000.0 / lsb_per_dps * kDegToRad;
    EXPECT_NEAR(si.gyro_rad_s.x(), expected, 1e-3 * expected) << range;
    EXPECT_NEAR(si.gyro_rad_s.y(), -expected, 1e-3 * expected) << range;
    EXPECT_EQ(si.gyro_rad_s.z(), 0.0);
  }
  // Exactly: half the count span is the full range.
  RawSample s;
  s.gyro = {16384, 0, 0};
  EXPECT_DOUBLE_EQ(to_si(s, config(2000)).gyro_rad_s.x(), 1000.0 * kDegToRad);
}

TEST(HidReport, AccelCountsMatchTheDatasheetSensitivityAtEveryRange) {
  // BMX055 accelerometer, 12 bit: 0.98, 1.95, 3.91, 7.81 mg per LSB.
  const std::pair<uint8_t, double> table[] = {{2, 0.98}, {4, 1.95}, {8, 3.91}, {16, 7.81}};
  for (const auto& [range, mg_per_lsb] : table) {
    RawSample s;
    s.accel = {1000, -1000, 1};
    const SiSample si = to_si(s, config(2000, range));
    const double expected = 1000.0 * mg_per_lsb * 1e-3 * 9.80665;
    EXPECT_NEAR(si.accel_m_s2.x(), expected, 5e-3 * expected) << int(range);
    EXPECT_NEAR(si.accel_m_s2.y(), -expected, 5e-3 * expected) << int(range);
  }
  RawSample s;
  s.accel = {0, 0, 1024};  // 1 g at ±2 g
  EXPECT_DOUBLE_EQ(to_si(s, config(2000, 2)).accel_m_s2.z(), 9.80665);
}

TEST(HidReport, TemperatureMagnetometerAndEmgScales) {
  const DeviceConfig c = config();
  RawSample s = sample(0, 0);
  SiSample si = to_si(s, c);
  EXPECT_DOUBLE_EQ(si.temperature_c, 0.0);  // -46 counts at 0.5 K from 23 °C
  s.temperature = 2;
  EXPECT_DOUBLE_EQ(to_si(s, c).temperature_c, 24.0);
  s.temperature = 0;
  EXPECT_DOUBLE_EQ(to_si(s, c).temperature_c, 23.0);
  EXPECT_TRUE(si.mag_valid);
  EXPECT_DOUBLE_EQ(si.mag_ut.x(), 10.0);
  EXPECT_DOUBLE_EQ(si.mag_ut.y(), -2.0);
  ASSERT_EQ(si.emg_v.size(), 2u);
  EXPECT_NEAR(si.emg_v[0], 1000 * 805.664e-6, 1e-12);
  EXPECT_NEAR(si.emg_v[1], 3.3, 1e-3);  // a 12-bit ADC at full scale over 3.3 V

  s.flags = 0;
  si = to_si(s, c);
  EXPECT_TRUE(std::isnan(si.temperature_c));
  EXPECT_FALSE(si.mag_valid);
  EXPECT_TRUE(si.emg_v.empty());
  s.flags = kEmg1Valid;  // one of two channels: that one, and NaN for the other
  si = to_si(s, c);
  ASSERT_EQ(si.emg_v.size(), 2u);
  EXPECT_TRUE(std::isnan(si.emg_v[0]));
  EXPECT_NEAR(si.emg_v[1], 3.3, 1e-3);
}

TEST(HidReport, SaturationFromTheDeviceFlagOrACountAtFullScale) {
  const DeviceConfig c = config();
  RawSample s;
  EXPECT_FALSE(to_si(s, c).gyro_saturated);
  s.gyro = {0, 32766, 0};
  EXPECT_FALSE(to_si(s, c).gyro_saturated);
  s.gyro = {0, 32767, 0};
  EXPECT_TRUE(to_si(s, c).gyro_saturated);
  s.gyro = {-32768, 0, 0};
  EXPECT_TRUE(to_si(s, c).gyro_saturated);
  EXPECT_FALSE(to_si(s, c).accel_saturated);
  s.accel = {0, 0, -2048};
  EXPECT_TRUE(to_si(s, c).accel_saturated);
  s.accel = {2046, 0, 0};
  EXPECT_FALSE(to_si(s, c).accel_saturated);
  s.accel = {2047, 0, 0};
  EXPECT_TRUE(to_si(s, c).accel_saturated);
  RawSample flagged;
  flagged.flags = kGyroSaturated | kAccelSaturated;
  EXPECT_TRUE(to_si(flagged, c).gyro_saturated);
  EXPECT_TRUE(to_si(flagged, c).accel_saturated);
}

// --- malformed input reports: each an error with a reason, never a crash ---------------------

Parsed<InputReport> parse(const std::vector<uint8_t>& b) {
  return parse_input_report(b.data(), b.size(), config());
}

std::vector<uint8_t> good_input() {
  InputReport in;
  in.samples = {sample(1, 1000)};
  const Report r = encode_input_report(in);
  return {r.begin(), r.end()};
}

TEST(HidReport, WrongLengthIsRejected) {
  EXPECT_EQ(parse_input_report(nullptr, 0, config()).error, ParseError::kWrongLength);
  for (size_t n :
       {size_t(0), size_t(1), size_t(4), size_t(33), size_t(63), size_t(65), size_t(128)}) {
    std::vector<uint8_t> b = good_input();
    b.resize(n, 0);
    const auto p = parse(b);
    EXPECT_EQ(p.error, ParseError::kWrongLength) << n;
    EXPECT_NE(p.reason.find(std::to_string(n) + " bytes, expected 64"), std::string::npos)
        << p.reason;
  }
}

TEST(HidReport, WrongReportIdIsRejected) {
  std::vector<uint8_t> b = good_input();
  b[0] = 0x02;
  const auto p = parse(b);
  EXPECT_EQ(p.error, ParseError::kWrongReportId);
  EXPECT_NE(p.reason.find("report id 0x02, expected 0x01"), std::string::npos) << p.reason;
}

TEST(HidReport, WrongVersionIsRejected) {
  for (uint8_t v : {uint8_t(0), uint8_t(2), uint8_t(255)}) {
    std::vector<uint8_t> b = good_input();
    b[1] = v;
    const auto p = parse(b);
    EXPECT_EQ(p.error, ParseError::kWrongVersion);
    EXPECT_NE(p.reason.find("protocol version " + std::to_string(v)), std::string::npos)
        << p.reason;
  }
}

TEST(HidReport, SampleCountOutsideOneToTwoIsRejected) {
  for (uint8_t n : {uint8_t(0), uint8_t(3), uint8_t(255)}) {
    std::vector<uint8_t> b = good_input();
    b[2] = n;
    const auto p = parse(b);
    EXPECT_EQ(p.error, ParseError::kBadSampleCount) << int(n);
    EXPECT_NE(p.reason.find("says " + std::to_string(n) + " samples"), std::string::npos)
        << p.reason;
  }
  std::vector<uint8_t> b = good_input();
  b[2] = 2;  // the second sample slot is zeros: a valid sample
  EXPECT_TRUE(parse(b).ok());
}

TEST(HidReport, AccelCountBeyondItsResolutionRejectsTheWholeReport) {
  InputReport in;
  in.samples = {sample(1, 1000), sample(2, 2000)};
  in.samples[1].accel[2] = 2048;  // one past 12-bit
  const Report r = encode_input_report(in);
  const auto p = parse_input_report(r.data(), r.size(), config());
  EXPECT_EQ(p.error, ParseError::kValueOutOfRange);
  EXPECT_NE(p.reason.find("sample 1: accelerometer z count 2048 exceeds 12 bits"),
            std::string::npos)
      << p.reason;
  in.samples[1].accel[2] = -2049;
  const Report r2 = encode_input_report(in);
  EXPECT_EQ(parse_input_report(r2.data(), r2.size(), config()).error, ParseError::kValueOutOfRange);
  // At 14 bits the same count is fine.
  DeviceConfig c14 = config();
  c14.accel_bits = 14;
  EXPECT_TRUE(parse_input_report(r2.data(), r2.size(), c14).ok());
}

TEST(HidReport, ReservedBitsAreIgnored) {
  std::vector<uint8_t> b = good_input();
  b[3] = 0xFE;        // reserved report flags
  b[4 + 25] |= 0xC0;  // reserved sample flags
  EXPECT_TRUE(parse(b).ok());
}

// docs/hid_protocol.md host rule 8: with one sample the second slot is not read at all.
TEST(HidReport, TheUnusedSecondSlotIsNotRead) {
  InputReport in;
  in.samples = {sample(1, 1000)};
  Report r = encode_input_report(in);
  for (size_t i = 4 + 30; i < r.size(); ++i)
    r[i] = 0xA5;  // an accelerometer count beyond 12 bits, too
  const auto p = parse_input_report(r.data(), r.size(), config());
  ASSERT_TRUE(p.ok()) << p.reason;
  ASSERT_EQ(p.value.samples.size(), 1u);
  EXPECT_EQ(p.value.samples[0].counter, 1);
  EXPECT_EQ(p.value.samples[0].accel[1], -2000);
}

// Host rule 9: reserved feature bytes and the bytes after the serial's NUL change nothing.
TEST(HidReport, ReservedFeatureBytesAreIgnored) {
  Report r = encode_feature_report(config());
  for (size_t i : {17, 18, 19}) r[i] = 0xFF;
  for (size_t i = 52; i < 64; ++i) r[i] = 0xFF;
  for (size_t i = 20 + 11; i < 52; ++i) r[i] = 0x07;  // after "FA055-0001" and its NUL
  const auto p = parse_feature_report(r.data(), r.size());
  ASSERT_TRUE(p.ok()) << p.reason;
  EXPECT_EQ(p.value.serial, "FA055-0001");
  EXPECT_EQ(p.value.odr_hz, 1000);
  EXPECT_EQ(p.value.emg_channels, 2);
  EXPECT_EQ(p.value.emg_lsb_nv, 805664u);
}

// --- malformed feature reports ---------------------------------------------------------------

std::string feature_error(const std::function<void(Report&)>& mutate, ParseError expected) {
  Report r = encode_feature_report(config());
  mutate(r);
  const auto p = parse_feature_report(r.data(), r.size());
  EXPECT_EQ(p.error, expected) << p.reason;
  return p.reason;
}

TEST(HidReport, FeatureReportFieldsOutsideTheProtocolAreRejectedByName) {
  const auto K = ParseError::kBadConfig;
  EXPECT_NE(feature_error(
                [](Report& r) {
                  r[2] = 44;
                  r[3] = 1;
                },
                K)
                .find("gyro range 300 deg/s"),
            std::string::npos);
  EXPECT_NE(feature_error([](Report& r) { r[4] = 3; }, K).find("accelerometer range 3 g"),
            std::string::npos);
  EXPECT_NE(feature_error([](Report& r) { r[5] = 17; }, K).find("gyro resolution 17 bits"),
            std::string::npos);
  EXPECT_NE(feature_error([](Report& r) { r[6] = 7; }, K).find("accelerometer resolution 7 bits"),
            std::string::npos);
  EXPECT_NE(feature_error([](Report& r) { r[7] = 0; }, K).find("samples per report 0"),
            std::string::npos);
  EXPECT_NE(feature_error([](Report& r) { r[7] = 3; }, K).find("samples per report 3"),
            std::string::npos);
  EXPECT_NE(feature_error(
                [](Report& r) {
                  r[8] = 0;
                  r[9] = 0;
                },
                K)
                .find("output data rate 0 Hz"),
            std::string::npos);
  EXPECT_NE(feature_error(
                [](Report& r) {
                  r[8] = 0xD1;
                  r[9] = 0x07;
                },
                K)
                .find("output data rate 2001 Hz"),
            std::string::npos);
  EXPECT_NE(feature_error([](Report& r) { r[16] = 3; }, K).find("EMG channels 3"),
            std::string::npos);
  EXPECT_NE(feature_error([](Report& r) { r[22] = 0x07; }, K).find("serial number byte 2 is 0x07"),
            std::string::npos);
  EXPECT_NE(feature_error(
                [](Report& r) {
                  for (int i = 20; i < 52; ++i) r[i] = 'A';
                },
                K)
                .find("not NUL-terminated"),
            std::string::npos);
  EXPECT_NE(feature_error([](Report& r) { r[0] = 0x01; }, ParseError::kWrongReportId)
                .find("report id 0x01, expected 0x02"),
            std::string::npos);
  EXPECT_NE(feature_error([](Report& r) { r[1] = 2; }, ParseError::kWrongVersion)
                .find("protocol version 2"),
            std::string::npos);
  const Report r = encode_feature_report(config());
  EXPECT_EQ(parse_feature_report(r.data(), 63).error, ParseError::kWrongLength);
  EXPECT_EQ(parse_feature_report(nullptr, 64).error, ParseError::kWrongLength);
}

TEST(HidReport, AnEmptySerialIsAllowed) {
  DeviceConfig c = config();
  c.serial.clear();
  const Report r = encode_feature_report(c);
  const auto p = parse_feature_report(r.data(), r.size());
  ASSERT_TRUE(p.ok()) << p.reason;
  EXPECT_EQ(p.value.serial, "");
}

// --- counter and clock unwrapping ------------------------------------------------------------

TEST(HidSampleClock, ContiguousSamplesAcrossTheCounterAndClockWraps) {
  SampleClock c;
  const uint32_t t0 = 0xFFFFFC18u;  // 1000 µs before the 32-bit clock wraps
  Step s = step(c, 65534, t0, 1000);
  EXPECT_EQ(s.kind, StepKind::kFirst);
  EXPECT_EQ(s.counter, 65534);
  EXPECT_EQ(s.time_us, int64_t(t0));
  s = step(c, 65535, t0 + 1000u, 1000);  // the clock wraps to 0 here
  EXPECT_EQ(s.kind, StepKind::kNext);
  EXPECT_EQ(s.counter, 65535);
  EXPECT_EQ(s.time_us, int64_t(t0) + 1000);
  s = step(c, 0, t0 + 2000u, 1000);  // the counter wraps
  EXPECT_EQ(s.kind, StepKind::kNext);
  EXPECT_EQ(s.missing, 0);
  EXPECT_EQ(s.counter, 65536);
  EXPECT_EQ(s.time_us, int64_t(t0) + 2000);
  s = step(c, 1, t0 + 3000u, 1000);
  EXPECT_EQ(s.counter, 65537);
  EXPECT_EQ(s.time_us, 4294967296LL + 2000);
}

TEST(HidSampleClock, ManyWrapsKeepCounting) {
  SampleClock c;
  int64_t last = -1;
  for (int64_t k = 0; k < 3 * 65536 + 5; ++k) {
    const Step s = step(c, uint16_t(k), uint32_t(k * 1000), 1000);
    ASSERT_EQ(s.counter, k);
    ASSERT_EQ(s.time_us, k * 1000);
    ASSERT_TRUE(s.kind == StepKind::kFirst || s.kind == StepKind::kNext) << k;
    last = s.counter;
  }
  EXPECT_EQ(last, 3 * 65536 + 4);
}

TEST(HidSampleClock, AForwardJumpIsAGapOfKnownSize) {
  SampleClock c;
  step(c, 65533, 1000, 1000);
  const Step s = step(c, 2, 6000, 1000);  // 65534, 65535, 0, 1 missing
  EXPECT_EQ(s.kind, StepKind::kGap);
  EXPECT_EQ(s.missing, 4);
  EXPECT_EQ(s.counter, 65538);
  EXPECT_EQ(s.time_us, 6000);
  EXPECT_FALSE(s.restarted);
}

TEST(HidSampleClock, ARepeatedCounterIsADuplicateAndChangesNothing) {
  SampleClock c;
  step(c, 10, 1000, 1000);
  EXPECT_EQ(step(c, 10, 1000, 1000).kind, StepKind::kDuplicate);
  const Step s = step(c, 11, 2000, 1000);
  EXPECT_EQ(s.kind, StepKind::kNext);
  EXPECT_EQ(s.counter, 11);
}

TEST(HidSampleClock, ABackwardCounterIsARestartAndTimeStillMovesForward) {
  SampleClock c;
  step(c, 5000, 5000000, 1000);
  const Step s = step(c, 0, 0, 1000);
  EXPECT_EQ(s.kind, StepKind::kGap);
  EXPECT_TRUE(s.restarted);
  EXPECT_EQ(s.counter, 5001);
  EXPECT_EQ(s.time_us, 5001000);
  const Step n = step(c, 1, 1000, 1000);  // and the new run continues from there
  EXPECT_EQ(n.kind, StepKind::kNext);
  EXPECT_EQ(n.counter, 5002);
  EXPECT_EQ(n.time_us, 5002000);
}

TEST(HidSampleClock, AfterAnOutageARebootedDeviceIsRebasedByTheOutageLength) {
  SampleClock c;
  step(c, 40000, 40000000, 1000);
  mark_interruption(c, 500000);           // away 0.5 s at 1 kHz: about 500 periods
  const Step s = step(c, 3, 3000, 1000);  // booted again, a few samples in
  EXPECT_EQ(s.kind, StepKind::kGap);
  EXPECT_TRUE(s.restarted);
  EXPECT_EQ(s.missing, 499);
  EXPECT_EQ(s.counter, 40500);
  EXPECT_EQ(s.time_us, 40500000);
}

TEST(HidSampleClock, AfterAnOutageADeviceThatKeptRunningKeepsItsExactCount) {
  SampleClock c;
  step(c, 100, 100000, 1000);
  mark_interruption(c, 300000);
  const Step s = step(c, 420, 420000, 1000);  // its clock ran on through the 0.3 s
  EXPECT_EQ(s.kind, StepKind::kGap);
  EXPECT_FALSE(s.restarted);
  EXPECT_EQ(s.missing, 319);
  EXPECT_EQ(s.counter, 420);
  EXPECT_EQ(s.time_us, 420000);
}

TEST(HidSampleClock, AfterAnOutageAShortRunThatLooksForwardIsStillARestart) {
  // The counter and clock step forward, but by far less than the outage: a reboot, not the same
  // run.
  SampleClock c;
  step(c, 500, 500000, 1000);
  mark_interruption(c, 2000000);
  const Step s = step(c, 600, 600000, 1000);
  EXPECT_TRUE(s.restarted);
  EXPECT_EQ(s.missing, 1999);
  EXPECT_EQ(s.time_us, 2500000);
}

}  // namespace

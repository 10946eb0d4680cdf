// A randomized test of the HID report parsers, short enough for every CI run: hundreds of
// thousands of random, truncated and bit-flipped reports. No input may crash or read out of
// bounds (run it under ASan to see the latter: -DCMAKE_CXX_FLAGS=-fsanitize=address), and
// whatever parses must be physically possible: finite, within the configured full scale,
// 1 or 2 samples; the unwrapped counter only ever increases. fuzz/ holds the libFuzzer target
// for longer runs.
#include "acquisition/hid_report.hpp"
#include "acquisition/hid_sample_clock.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <random>

using namespace forearm::hid;

namespace {

DeviceConfig fuzz_config(std::mt19937_64& rng) {
  static const uint16_t gyro[] = {125, 250, 500, 1000, 2000};
  static const uint8_t accel[] = {2, 4, 8, 16};
  DeviceConfig c;
  c.gyro_range_dps = gyro[rng() % 5];
  c.accel_range_g = accel[rng() % 4];
  c.gyro_bits = uint8_t(8 + rng() % 9);
  c.accel_bits = uint8_t(8 + rng() % 9);
  c.odr_hz = uint16_t(1 + rng() % 2000);
  c.emg_channels = uint8_t(rng() % 3);
  c.emg_lsb_nv = uint32_t(rng());
  c.serial = "FUZZ";
  return c;
}

Report valid_input(std::mt19937_64& rng, const DeviceConfig& c) {
  InputReport in;
  const int n = 1 + int(rng() % 2);
  const int32_t accel_lim = 1 << (c.accel_bits - 1), gyro_lim = 1 << (c.gyro_bits - 1);
  for (int i = 0; i < n; ++i) {
    RawSample s;
    s.counter = uint16_t(rng());
    s.timestamp_us = uint32_t(rng());
    for (int a = 0; a < 3; ++a) {
      s.gyro[a] = int16_t(int32_t(rng() % uint32_t(2 * gyro_lim)) - gyro_lim);
      s.accel[a] = int16_t(int32_t(rng() % uint32_t(2 * accel_lim)) - accel_lim);
      s.mag[a] = int16_t(rng());
    }
    s.temperature = int8_t(rng());
    s.flags = uint8_t(rng());
    s.emg = {uint16_t(rng()), uint16_t(rng())};
    in.samples.push_back(s);
  }
  return encode_input_report(in);
}

// The invariants of a parsed report; returns false (and says why) on the first violation.
::testing::AssertionResult physically_possible(const InputReport& r, const DeviceConfig& c) {
  if (r.samples.empty() || r.samples.size() > size_t(kMaxSamplesPerReport)) {
    return ::testing::AssertionFailure() << r.samples.size() << " samples";
  }
  const double g_fs = gyro_full_scale_rad_s(c), a_fs = accel_full_scale_m_s2(c);
  for (const RawSample& raw : r.samples) {
    const SiSample s = to_si(raw, c);
    if (!s.gyro_rad_s.allFinite() || !s.accel_m_s2.allFinite() || !s.mag_ut.allFinite()) {
      return ::testing::AssertionFailure() << "non-finite value";
    }
    if (s.gyro_rad_s.cwiseAbs().maxCoeff() > g_fs)
      return ::testing::AssertionFailure() << "gyro beyond full scale";
    if (s.accel_m_s2.cwiseAbs().maxCoeff() > a_fs)
      return ::testing::AssertionFailure() << "accel beyond full scale";
    if (!std::isnan(s.temperature_c) &&
        (s.temperature_c < 23.0 - 64.0 || s.temperature_c > 23.0 + 63.5)) {
      return ::testing::AssertionFailure() << "temperature " << s.temperature_c;
    }
    if (!s.emg_v.empty() && s.emg_v.size() != c.emg_channels)
      return ::testing::AssertionFailure() << "EMG channels";
    const uint8_t valid_bits[2] = {kEmg0Valid, kEmg1Valid};
    for (size_t i = 0; i < s.emg_v.size(); ++i) {
      const double v = s.emg_v[i];
      // A channel whose valid bit is clear is NaN (the electrode is off); a valid one is a reading.
      if (!(raw.flags & valid_bits[i])) {
        if (!std::isnan(v))
          return ::testing::AssertionFailure() << "EMG channel " << i << " invalid but " << v;
        continue;
      }
      if (!std::isfinite(v) || v < 0 || v > 65535 * 4.295)
        return ::testing::AssertionFailure() << "EMG " << v;
    }
  }
  return ::testing::AssertionSuccess();
}

TEST(HidFuzz, RandomAndMutatedInputReportsNeverCrashAndParseOnlyToPossibleValues) {
  std::mt19937_64 rng(20261214);
  const auto start = std::chrono::steady_clock::now();
  int64_t parsed = 0, rejected = 0;
  std::vector<uint8_t> buf;
  for (int round = 0; round < 2000; ++round) {
    const DeviceConfig c = fuzz_config(rng);
    SampleClock clock;
    int64_t last_counter = std::numeric_limits<int64_t>::min();
    int64_t last_time = std::numeric_limits<int64_t>::min();
    for (int i = 0; i < 100; ++i) {
      const int mode = int(rng() % 4);
      if (mode == 0) {  // pure noise of any length, sometimes with a plausible header
        buf.resize(rng() % 80);
        for (auto& b : buf) b = uint8_t(rng());
        if (buf.size() >= 2 && rng() % 2) {
          buf[0] = kInputReportId;
          buf[1] = kProtocolVersion;
        }
      } else {  // a valid report with 1..8 flipped bits, sometimes truncated or extended
        const Report r = valid_input(rng, c);
        buf.assign(r.begin(), r.end());
        const int flips = mode == 1 ? 0 : 1 + int(rng() % 8);
        for (int f = 0; f < flips; ++f) buf[rng() % buf.size()] ^= uint8_t(1u << (rng() % 8));
        if (mode == 3 && rng() % 4 == 0) buf.resize(rng() % 70);
      }
      // Parse from a heap copy of exactly the right size, so an out-of-bounds read would be
      // past a heap block (what ASan catches), not into the rest of a vector's capacity.
      std::unique_ptr<uint8_t[]> exact(new uint8_t[buf.size() + (buf.empty() ? 1 : 0)]);
      std::copy(buf.begin(), buf.end(), exact.get());
      const auto p = parse_input_report(exact.get(), buf.size(), c);
      if (!p.ok()) {
        ++rejected;
        ASSERT_FALSE(p.reason.empty());
        continue;
      }
      ++parsed;
      ASSERT_TRUE(physically_possible(p.value, c)) << "round " << round << " report " << i;
      if (mode == 1) {
        ASSERT_EQ(p.value.samples.size(), size_t(buf[2]));
      }
      for (const RawSample& s : p.value.samples) {
        const Step st = step(clock, s.counter, s.timestamp_us, c.odr_hz);
        if (st.kind == StepKind::kDuplicate) continue;
        ASSERT_GT(st.counter, last_counter);
        ASSERT_GE(st.time_us, last_time);  // never backwards
        ASSERT_GE(st.missing, 0);
        last_counter = st.counter;
        last_time = st.time_us;
      }
    }
  }
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("%lld reports parsed, %lld rejected in %.2f s\n", (long long)parsed,
              (long long)rejected, elapsed);
  // Both paths were exercised in earnest.
  EXPECT_GT(parsed, 40000);
  EXPECT_GT(rejected, 40000);
  EXPECT_LT(elapsed, 10.0);  // ~0.3 s here; a generous bound for a loaded CI machine
}

TEST(HidFuzz, RandomAndMutatedFeatureReportsParseOnlyToProtocolValues) {
  std::mt19937_64 rng(7);
  int64_t parsed = 0, rejected = 0;
  for (int i = 0; i < 100000; ++i) {
    Report r = encode_feature_report(fuzz_config(rng));
    std::vector<uint8_t> buf(r.begin(), r.end());
    const int flips = int(rng() % 4);
    for (int f = 0; f < flips; ++f) buf[rng() % buf.size()] ^= uint8_t(1u << (rng() % 8));
    if (rng() % 8 == 0) buf.resize(rng() % 70);
    const auto p = parse_feature_report(buf.data(), buf.size());
    if (!p.ok()) {
      ++rejected;
      continue;
    }
    ++parsed;
    const DeviceConfig& c = p.value;
    ASSERT_TRUE(c.gyro_range_dps == 125 || c.gyro_range_dps == 250 || c.gyro_range_dps == 500 ||
                c.gyro_range_dps == 1000 || c.gyro_range_dps == 2000);
    ASSERT_TRUE(c.accel_range_g == 2 || c.accel_range_g == 4 || c.accel_range_g == 8 ||
                c.accel_range_g == 16);
    ASSERT_TRUE(c.gyro_bits >= 8 && c.gyro_bits <= 16 && c.accel_bits >= 8 && c.accel_bits <= 16);
    ASSERT_TRUE(c.odr_hz >= 1 && c.odr_hz <= 2000 && c.emg_channels <= 2);
    ASSERT_LT(c.serial.size(), kSerialSize);
    for (char ch : c.serial) ASSERT_TRUE(ch >= 0x20 && ch <= 0x7E);
  }
  EXPECT_GT(parsed, 10000);
  EXPECT_GT(rejected, 10000);
}

}  // namespace

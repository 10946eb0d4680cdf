// libFuzzer target for the HID report parsers (docs/hid_protocol.md). The first input byte picks
// a device configuration, the rest is the report. Crashes, out-of-bounds reads (ASan) and
// undefined behaviour (UBSan) are findings; so is a parsed report with impossible values.
//
//   cmake -S fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ && cmake --build build-fuzz
//   build-fuzz/hid_report_fuzzer -max_total_time=60
//
// Built with another compiler it becomes a driver that runs the given files, or random inputs.
#include "acquisition/hid_report.hpp"
#include "acquisition/hid_sample_clock.hpp"

#include <cmath>
#include <cstdint>
#include <cstdlib>

using namespace forearm::hid;

namespace {

DeviceConfig config_from(uint8_t b) {
  static const uint16_t gyro[] = {125, 250, 500, 1000, 2000};
  static const uint8_t accel[] = {2, 4, 8, 16};
  DeviceConfig c;
  c.gyro_range_dps = gyro[b % 5];
  c.accel_range_g = accel[(b / 5) % 4];
  c.accel_bits = (b & 0x80) ? 14 : 12;
  c.emg_channels = uint8_t(b % 3);
  c.emg_lsb_nv = 805664;
  return c;
}

void check(bool ok) {
  if (!ok) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const DeviceConfig c = config_from(data[0]);
  const auto feature = parse_feature_report(data + 1, size - 1);
  if (feature.ok()) check(feature.value.odr_hz >= 1 && feature.value.serial.size() < kSerialSize);
  const auto p = parse_input_report(data + 1, size - 1, c);
  if (!p.ok()) {
    check(!p.reason.empty());
    return 0;
  }
  check(!p.value.samples.empty() && p.value.samples.size() <= size_t(kMaxSamplesPerReport));
  SampleClock clock;
  for (const RawSample& raw : p.value.samples) {
    const SiSample s = to_si(raw, c);
    check(s.gyro_rad_s.allFinite() && s.accel_m_s2.allFinite());
    check(s.gyro_rad_s.cwiseAbs().maxCoeff() <= gyro_full_scale_rad_s(c));
    check(s.accel_m_s2.cwiseAbs().maxCoeff() <= accel_full_scale_m_s2(c));
    step(clock, raw.counter, raw.timestamp_us, 1000);
  }
  return 0;
}

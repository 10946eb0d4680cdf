// The firmware's serial frame encoder (firmware/protocol/forearm_serial_frame.c) against the
// host's decoder and encoder (src/acquisition/serial_frame.*, the reference): the same bytes on
// the wire, every field through the host's parser, and the request reader finding exactly the
// host's device-info requests in a noisy stream.
#include "../firmware/protocol/forearm_serial_frame.h"
#include "acquisition/serial_frame.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <random>

namespace forearm {
namespace {

using Bytes = std::vector<uint8_t>;

TEST(FirmwareSerialFrame, CrcHasTheCheckValue) {
  const uint8_t check[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(fa_crc16_ccitt_false(check, 9), 0x29B1);
}

TEST(FirmwareSerialFrame, SampleFramesAreTheHostsBytes) {
  std::mt19937 rng(5);
  hid::DeviceConfig config;
  config.accel_bits = 16;  // any counts are in range
  for (int k = 0; k < 500; ++k) {
    fa_sample fs{};
    hid::RawSample hs;
    hs.counter = fs.counter = uint16_t(rng());
    hs.timestamp_us = fs.timestamp_us = uint32_t(rng()) & (k % 2 ? 0xFFFFFFFFu : 0x0000FF00u);  // many zero bytes too
    for (int i = 0; i < 3; ++i) {
      hs.gyro[i] = fs.gyro[i] = int16_t(k % 3 ? rng() : 0);
      hs.accel[i] = fs.accel[i] = int16_t(rng() % 4096 - 2048);
      hs.mag[i] = fs.mag[i] = int16_t(rng());
    }
    hs.temperature = fs.temperature = int8_t(rng());
    hs.flags = fs.flags = uint8_t(rng() & 0x3F);
    hs.emg = {uint16_t(rng()), uint16_t(rng())};
    fs.emg[0] = hs.emg[0];
    fs.emg[1] = hs.emg[1];
    const uint8_t report_flags = uint8_t(k % 2);
    uint8_t out[FA_SERIAL_MAX_FRAME];
    const uint8_t n = fa_encode_sample_frame(out, &fs, report_flags);
    const Bytes wire(out, out + n);
    ASSERT_EQ(wire, serial::encode_frame(serial::sample_payload(hs, report_flags))) << k;
    serial::FrameDecoder d;
    std::vector<Bytes> frames;
    d.feed(wire.data(), wire.size(), frames);
    ASSERT_EQ(frames.size(), 1u);
    const auto parsed = serial::parse_sample_payload(frames[0], config);
    ASSERT_TRUE(parsed.ok()) << parsed.reason;
    EXPECT_EQ(parsed.value.sample.counter, hs.counter);
    EXPECT_EQ(parsed.value.sample.timestamp_us, hs.timestamp_us);
    EXPECT_EQ(parsed.value.sample.accel, hs.accel);
    EXPECT_EQ(parsed.value.report_flags, report_flags);
  }
}

TEST(FirmwareSerialFrame, InfoFrameIsTheHostsFeatureReportFrame) {
  fa_config fc{};
  fc.gyro_range_dps = 1000;
  fc.accel_range_g = 8;
  fc.gyro_bits = 16;
  fc.accel_bits = 12;
  fc.samples_per_report = 1;
  fc.odr_hz = 1000;
  fc.firmware_major = 1;
  fc.emg_channels = 2;
  fc.emg_lsb_nv = 805664;
  std::strcpy(fc.serial, "FA055-0A1B2C3D");
  uint8_t out[FA_SERIAL_MAX_FRAME];
  const uint8_t n = fa_encode_info_frame(out, &fc);
  ASSERT_LE(n, FA_SERIAL_MAX_FRAME);
  serial::FrameDecoder d;
  std::vector<Bytes> frames;
  d.feed(out, n, frames);
  ASSERT_EQ(frames.size(), 1u);
  const auto parsed = hid::parse_feature_report(frames[0].data(), frames[0].size());
  ASSERT_TRUE(parsed.ok()) << parsed.reason;
  EXPECT_EQ(parsed.value.gyro_range_dps, 1000);
  EXPECT_EQ(parsed.value.emg_lsb_nv, 805664u);
  EXPECT_EQ(parsed.value.serial, "FA055-0A1B2C3D");
  EXPECT_EQ(Bytes(out, out + n), serial::encode_frame(serial::info_payload(parsed.value)));
}

TEST(FirmwareSerialFrame, TheRequestReaderFindsExactlyTheHostsRequests) {
  const Bytes request = serial::encode_frame(serial::info_request_payload());
  Bytes bad = request;
  bad[3] ^= 0x10;  // a flipped bit: not a request
  hid::DeviceConfig c;
  const Bytes info = serial::encode_frame(serial::info_payload(c));
  Bytes stream;
  const auto add = [&stream](const Bytes& b) { stream.insert(stream.end(), b.begin(), b.end()); };
  add({'h', 'i', 0x05, 0x03});  // garbage, with the start of a request
  add(request);
  add(bad);
  add(info);
  add(Bytes(300, 0x05));  // a long stretch without a delimiter
  add(request);
  add(request);
  fa_request_reader r;
  fa_request_reader_init(&r);
  int found = 0;
  for (uint8_t b : stream) found += fa_request_reader_feed(&r, b);
  EXPECT_EQ(found, 3);
}

}  // namespace
}  // namespace forearm

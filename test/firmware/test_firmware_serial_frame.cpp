// The firmware's serial frame encoder (firmware/protocol/forearm_serial_frame.c) against the
// host's decoder and encoder (src/acquisition/serial_frame.*, the reference): the same bytes on
// the wire, every field through the host's parser, and the request reader finding exactly the
// host's device-info requests in a noisy stream. The serial variant's link logic
// (firmware/board/serial_link.c) too: through a port that takes a few bytes at a time, every
// queued sample arrives once, in order, in valid frames, and every request gets its info frame.
#include "../firmware/board/serial_link.h"
#include "../firmware/protocol/forearm_serial_frame.h"
#include "acquisition/serial_frame.hpp"

#include <gtest/gtest.h>

#include <algorithm>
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
    hs.timestamp_us = fs.timestamp_us =
        uint32_t(rng()) & (k % 2 ? 0xFFFFFFFFu : 0x0000FF00u);  // many zero bytes too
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

fa_config link_config() {
  fa_config c{};
  c.gyro_range_dps = 2000;
  c.accel_range_g = 4;
  c.gyro_bits = 16;
  c.accel_bits = 12;
  c.samples_per_report = 1;
  c.odr_hz = 1000;
  c.firmware_major = 1;
  std::strcpy(c.serial, "FA055-00C0FFEE");
  return c;
}

// The board's queue and the link, served as the AVR main's serve_link() does, through a port
// that takes at most `room` bytes per loop.
struct LinkRig {
  fa_board board{};
  fa_serial_link link;
  Bytes wire;

  LinkRig() {
    board.config = link_config();
    fa_serial_link_init(&link);
  }
  void queue(const fa_sample& s) {
    ASSERT_LT(board.count, FA_QUEUE_LENGTH);
    board.queue[(board.head + board.count) % FA_QUEUE_LENGTH] = s;
    ++board.count;
  }
  void request() {
    for (uint8_t b : serial::encode_frame(serial::info_request_payload()))
      fa_serial_link_receive(&link, b);
  }
  void serve(unsigned room) {
    const uint8_t* bytes;
    uint8_t n;
    while ((n = fa_serial_link_next(&link, &board, &bytes)) != 0) {
      const uint8_t taken = uint8_t(std::min<unsigned>(n, room));
      wire.insert(wire.end(), bytes, bytes + taken);
      fa_serial_link_wrote(&link, taken);
      room -= taken;
      if (taken < n) break;
    }
  }
  std::vector<Bytes> frames(serial::FrameStats& stats) const {
    serial::FrameDecoder d;
    std::vector<Bytes> out;
    d.feed(wire.data(), wire.size(), out);
    stats = d.stats();
    return out;
  }
};

fa_sample link_sample(int i) {
  fa_sample s{};
  s.counter = uint16_t(65530 + i);  // wraps on the way
  s.timestamp_us = uint32_t(1000 * i);
  for (int k = 0; k < 3; ++k) {
    s.gyro[k] = int16_t(i % 4 ? 100 * i - 700 * k : 0);
    s.accel[k] = int16_t((37 * i + 5 * k) % 4096 - 2048);
  }
  s.temperature = int8_t(i % 50 - 25);
  s.flags = 0x08;
  return s;
}

TEST(FirmwareSerialLink, EverySampleArrivesOnceInWholeFramesThroughANarrowPort) {
  LinkRig rig;
  std::mt19937 rng(11);
  const int kSamples = 200;
  std::vector<size_t> request_at;  // wire bytes written when each request arrived
  int next = 0, flagged = -1;
  for (int loop = 0; next < kSamples || rig.board.count > 0 || rig.link.sent != rig.link.length ||
                     rig.link.info_asked;
       ++loop) {
    for (int k = int(rng() % 3); k > 0 && next < kSamples && rig.board.count < FA_QUEUE_LENGTH;
         --k) {
      if (next == 77) {
        rig.board.overflowed =
            1;  // as fa_board_poll does after lost samples: the next one taken says so
        flagged = next - rig.board.count;
      }
      rig.queue(link_sample(next++));
    }
    if (loop % 40 == 13) {
      rig.request();
      request_at.push_back(rig.wire.size());
    }
    rig.serve(rng() % 50);  // 0 to 49 bytes: frames are cut anywhere
  }
  ASSERT_GE(request_at.size(), 3u);
  ASSERT_GE(flagged, 0);

  serial::FrameStats stats;
  const auto frames = rig.frames(stats);
  EXPECT_EQ(stats.corrupt, 0) << stats.last_corrupt;
  hid::DeviceConfig config;  // the host's defaults match link_config's resolutions
  config.accel_bits = 12;
  int samples = 0, infos = 0;
  size_t wire_at = 0;  // where the frame being looked at starts, by the host's encoding
  for (const Bytes& f : frames) {
    ASSERT_FALSE(f.empty());
    if (f[0] == FA_SERIAL_SAMPLE_FRAME) {
      const auto parsed = serial::parse_sample_payload(f, config);
      ASSERT_TRUE(parsed.ok()) << parsed.reason;
      const fa_sample want = link_sample(samples);
      EXPECT_EQ(parsed.value.sample.counter, want.counter) << samples;
      EXPECT_EQ(parsed.value.sample.timestamp_us, want.timestamp_us) << samples;
      EXPECT_EQ(parsed.value.sample.gyro,
                (std::array<int16_t, 3>{want.gyro[0], want.gyro[1], want.gyro[2]}));
      EXPECT_EQ(parsed.value.sample.accel,
                (std::array<int16_t, 3>{want.accel[0], want.accel[1], want.accel[2]}));
      EXPECT_EQ(parsed.value.sample.temperature, want.temperature);
      EXPECT_EQ(parsed.value.report_flags, samples == flagged ? 1 : 0) << samples;
      ++samples;
    } else {
      ASSERT_EQ(f[0], FA_SERIAL_INFO_FRAME);
      const auto parsed = hid::parse_feature_report(f.data(), f.size());
      ASSERT_TRUE(parsed.ok()) << parsed.reason;
      EXPECT_EQ(parsed.value.serial, "FA055-00C0FFEE");
      EXPECT_EQ(parsed.value.samples_per_report, 1);
      // Sent at the next frame boundary: at most the frame in progress (38 bytes) before it.
      ASSERT_LT(size_t(infos), request_at.size());
      EXPECT_GE(wire_at, request_at[infos]) << infos;
      EXPECT_LE(wire_at, request_at[infos] + 38) << infos;
      ++infos;
    }
    wire_at += serial::encode_frame(f).size();
  }
  EXPECT_EQ(samples, kSamples);
  EXPECT_EQ(infos, int(request_at.size()));
  EXPECT_EQ(wire_at, rig.wire.size());  // nothing but whole frames on the wire
}

TEST(FirmwareSerialLink, ARequestIsAnsweredWithoutSamplesAndNothingElseIsSent) {
  LinkRig rig;  // as with the IMU missing: the queue stays empty
  rig.serve(64);
  EXPECT_TRUE(rig.wire.empty());
  rig.request();
  rig.serve(64);  // the info frame is 69 bytes: its end goes out in the next loop
  rig.serve(64);
  serial::FrameStats stats;
  const auto frames = rig.frames(stats);
  ASSERT_EQ(frames.size(), 1u);
  const auto parsed = hid::parse_feature_report(frames[0].data(), frames[0].size());
  ASSERT_TRUE(parsed.ok()) << parsed.reason;
  EXPECT_EQ(parsed.value.odr_hz, 1000);
  rig.serve(64);
  EXPECT_EQ(rig.wire.size(), serial::encode_frame(frames[0]).size());  // answered once
}

}  // namespace
}  // namespace forearm

// The serial link's framing (docs/serial_protocol.md): the CRC's published check value, COBS
// against the examples of its paper (Cheshire & Baker 1999) and round trips, and the decoder's
// promise: any single corrupted byte, any cut, and garbage lose only the frame they hit, never
// yield a frame that was not sent, and never the frames around it.
#include "acquisition/serial_frame.hpp"

#include <gtest/gtest.h>

#include <random>

using namespace forearm;
using namespace forearm::serial;

namespace {

using Bytes = std::vector<uint8_t>;

hid::RawSample sample(int k) {
  hid::RawSample s;
  s.counter = uint16_t(100 + k);
  s.timestamp_us = uint32_t(1000000 + 1000 * k);
  s.gyro = {int16_t(-300 * k), int16_t(7), int16_t(0)};  // zeros in the payload exercise COBS
  s.accel = {int16_t(2047), int16_t(-2048), int16_t(k)};
  s.mag = {int16_t(16), int16_t(0), int16_t(-16)};
  s.temperature = int8_t(-3);
  s.flags = hid::kTemperatureValid | hid::kMagValid;
  s.emg = {uint16_t(0), uint16_t(0xFFFF)};
  return s;
}

std::vector<Bytes> decode_all(const Bytes& stream, FrameStats* stats = nullptr) {
  FrameDecoder d;
  std::vector<Bytes> out;
  d.feed(stream.data(), stream.size(), out);
  if (stats) *stats = d.stats();
  return out;
}

Bytes cat(std::initializer_list<Bytes> parts) {
  Bytes out;
  for (const auto& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

}  // namespace

TEST(SerialFrame, CrcIsCcittFalseWithItsCheckValue) {
  const std::string check = "123456789";
  EXPECT_EQ(crc16_ccitt_false(reinterpret_cast<const uint8_t*>(check.data()), check.size()),
            0x29B1);
  EXPECT_EQ(crc16_ccitt_false(nullptr, 0), 0xFFFF);  // the initial value, nothing shifted in
}

TEST(SerialFrame, CobsMatchesThePapersExamples) {
  const std::vector<std::pair<Bytes, Bytes>> cases = {
      {{0x00}, {0x01, 0x01}},
      {{0x00, 0x00}, {0x01, 0x01, 0x01}},
      {{0x11, 0x22, 0x00, 0x33}, {0x03, 0x11, 0x22, 0x02, 0x33}},
      {{0x11, 0x22, 0x33, 0x44}, {0x05, 0x11, 0x22, 0x33, 0x44}},
      {{0x11, 0x00, 0x00, 0x00}, {0x02, 0x11, 0x01, 0x01, 0x01}},
  };
  for (const auto& [raw, enc] : cases) {
    EXPECT_EQ(cobs_encode(raw.data(), raw.size()), enc);
    Bytes back;
    ASSERT_TRUE(cobs_decode(enc.data(), enc.size(), back));
    EXPECT_EQ(back, raw);
  }
  // 254 non-zero bytes fill one block: code 0xFF, no zero implied after it.
  Bytes full(254);
  for (size_t i = 0; i < full.size(); ++i) full[i] = uint8_t(i + 1);
  const Bytes enc = cobs_encode(full.data(), full.size());
  ASSERT_EQ(enc.size(), 256u);
  EXPECT_EQ(enc[0], 0xFF);
  EXPECT_EQ(enc[255], 0x01);
}

TEST(SerialFrame, CobsRoundTripsRandomPayloadsAndNeverEmitsZero) {
  std::mt19937 rng(7);
  for (size_t n = 0; n < 600; n += 1 + n / 8) {
    Bytes raw(n);
    for (auto& b : raw) b = uint8_t(rng() % 4 == 0 ? 0 : rng());
    const Bytes enc = cobs_encode(raw.data(), raw.size());
    EXPECT_EQ(std::count(enc.begin(), enc.end(), 0), 0) << n;
    EXPECT_LE(enc.size(), n + 1 + n / 254 + 1);
    Bytes back;
    ASSERT_TRUE(cobs_decode(enc.data(), enc.size(), back)) << n;
    EXPECT_EQ(back, raw) << n;
  }
}

TEST(SerialFrame, SampleFrameCarriesTheHidSampleBytesExactly) {
  hid::DeviceConfig config;
  const hid::RawSample s = sample(5);
  const Bytes payload = sample_payload(s, hid::kFifoOverflow);
  ASSERT_EQ(payload.size(), kSampleFramePayload);
  EXPECT_EQ(payload[0], kSampleFrame);
  EXPECT_EQ(payload[1], hid::kProtocolVersion);
  // The 30 sample bytes are those of an input report's sample 0 (docs/hid_protocol.md).
  hid::InputReport in;
  in.samples = {s};
  const hid::Report report = hid::encode_input_report(in);
  EXPECT_TRUE(std::equal(payload.begin() + 3, payload.end(), report.begin() + hid::kSampleOffset));

  const Bytes wire = encode_frame(payload);
  EXPECT_EQ(wire.front(), 0);
  EXPECT_EQ(wire.back(), 0);
  EXPECT_EQ(wire.size(), kSampleFramePayload + 2 + 1 + 2);  // CRC, COBS code byte, two delimiters
  const auto frames = decode_all(wire);
  ASSERT_EQ(frames.size(), 1u);
  const auto parsed = parse_sample_payload(frames[0], config);
  ASSERT_TRUE(parsed.ok()) << parsed.reason;
  EXPECT_EQ(parsed.value.report_flags, hid::kFifoOverflow);
  const hid::RawSample& r = parsed.value.sample;
  EXPECT_EQ(r.counter, s.counter);
  EXPECT_EQ(r.timestamp_us, s.timestamp_us);
  EXPECT_EQ(r.gyro, s.gyro);
  EXPECT_EQ(r.accel, s.accel);
  EXPECT_EQ(r.mag, s.mag);
  EXPECT_EQ(r.temperature, s.temperature);
  EXPECT_EQ(r.flags, s.flags);
  EXPECT_EQ(r.emg, s.emg);
}

TEST(SerialFrame, InfoFrameIsTheFeatureReport) {
  hid::DeviceConfig c;
  c.gyro_range_dps = 250;
  c.odr_hz = 400;
  c.serial = "FA-SERIAL-7";
  const auto frames = decode_all(encode_frame(info_payload(c)));
  ASSERT_EQ(frames.size(), 1u);
  ASSERT_EQ(frames[0].size(), hid::kReportSize);
  const auto parsed = hid::parse_feature_report(frames[0].data(), frames[0].size());
  ASSERT_TRUE(parsed.ok()) << parsed.reason;
  EXPECT_EQ(parsed.value.gyro_range_dps, 250);
  EXPECT_EQ(parsed.value.odr_hz, 400);
  EXPECT_EQ(parsed.value.serial, "FA-SERIAL-7");
  EXPECT_EQ(decode_all(encode_frame(info_request_payload())),
            std::vector<Bytes>{Bytes({kInfoRequest, 1})});
}

TEST(SerialFrame, ABadSampleFrameSaysWhy) {
  hid::DeviceConfig c;
  Bytes p = sample_payload(sample(1));
  p[1] = 2;
  EXPECT_EQ(parse_sample_payload(p, c).error, hid::ParseError::kWrongVersion);
  EXPECT_EQ(parse_sample_payload(Bytes(p.begin(), p.end() - 1), c).error,
            hid::ParseError::kWrongLength);
  hid::RawSample big = sample(1);
  big.accel[0] = 2048;  // beyond 12 bits
  const auto r = parse_sample_payload(sample_payload(big), c);
  EXPECT_EQ(r.error, hid::ParseError::kValueOutOfRange);
  EXPECT_NE(r.reason.find("accelerometer x count 2048 exceeds 12 bits"), std::string::npos)
      << r.reason;
}

// Three frames in a row; the middle one is damaged in every way one byte can be.
void check_every_corruption(const std::vector<Bytes>& payloads) {
  const Bytes a = encode_frame(payloads[0]), b = encode_frame(payloads[1]),
              c = encode_frame(payloads[2]);
  const std::vector<Bytes> expected_ac = {payloads[0], payloads[2]};
  int cases = 0;
  for (size_t i = 0; i < b.size(); ++i) {
    for (int v = 0; v < 256; ++v) {
      if (v == b[i]) continue;
      Bytes bad = b;
      bad[i] = uint8_t(v);
      FrameStats stats;
      const auto frames = decode_all(cat({a, bad, c}), &stats);
      // A corrupted delimiter may leave b's bytes whole between the neighbours' delimiters: then
      // b still decodes and is b. Anything else must be rejected, never passed on altered.
      if (frames.size() == 3 && frames[1] == payloads[1]) {
        EXPECT_TRUE(i == 0 || i == b.size() - 1) << "byte " << i << " = " << v;
        EXPECT_EQ(frames[0], payloads[0]);
        EXPECT_EQ(frames[2], payloads[2]);
      } else {
        ASSERT_EQ(frames, expected_ac) << "byte " << i << " = " << v;
        EXPECT_GE(stats.corrupt, 1) << "byte " << i << " = " << v;
      }
      ++cases;
    }
  }
  EXPECT_EQ(cases, int(b.size()) * 255);
}

TEST(SerialFrame, EverySingleByteCorruptionLosesOnlyThatFrame) {
  check_every_corruption(
      {sample_payload(sample(0)), sample_payload(sample(1)), sample_payload(sample(2))});
  hid::DeviceConfig c;
  c.serial = "FA055-0001";
  c.emg_channels = 2;
  c.emg_lsb_nv = 805664;
  check_every_corruption({sample_payload(sample(0)), info_payload(c), sample_payload(sample(2))});
  check_every_corruption({info_payload(c), info_request_payload(), sample_payload(sample(2))});
}

TEST(SerialFrame, EveryTruncationLosesOnlyThatFrame) {
  const Bytes a = encode_frame(sample_payload(sample(0)));
  const Bytes b = encode_frame(sample_payload(sample(1)));
  const Bytes c = encode_frame(sample_payload(sample(2)));
  for (size_t k = 0; k < b.size() - 1; ++k) {  // b cut after k bytes, without its closing delimiter
    FrameStats stats;
    const auto frames = decode_all(cat({a, Bytes(b.begin(), b.begin() + long(k)), c}), &stats);
    ASSERT_EQ(frames, (std::vector<Bytes>{sample_payload(sample(0)), sample_payload(sample(2))}))
        << k;
    EXPECT_EQ(stats.corrupt, k <= 1 ? 0 : 1)
        << k;  // nothing or only b's opening delimiter: nothing to drop
  }
}

TEST(SerialFrame, GarbageBetweenFramesCostsNoFrame) {
  const Bytes a = encode_frame(sample_payload(sample(0)));
  const Bytes c = encode_frame(sample_payload(sample(2)));
  std::mt19937 rng(3);
  Bytes noise(1000);
  for (auto& x : noise) x = uint8_t(rng() | 1);  // no zero: one long stretch beyond any frame
  FrameStats stats;
  auto frames = decode_all(cat({a, noise, c}), &stats);
  EXPECT_EQ(frames, (std::vector<Bytes>{sample_payload(sample(0)), sample_payload(sample(2))}));
  EXPECT_EQ(stats.corrupt, 1);
  EXPECT_NE(stats.last_corrupt.find("1000 bytes without a frame delimiter"), std::string::npos)
      << stats.last_corrupt;
  // Noise with zeros in it: several stretches, each rejected.
  for (auto& x : noise) x = uint8_t(rng());
  frames = decode_all(cat({a, noise, c}), &stats);
  EXPECT_EQ(frames, (std::vector<Bytes>{sample_payload(sample(0)), sample_payload(sample(2))}));
  EXPECT_GT(stats.corrupt, 1);
}

TEST(SerialFrame, BytesMayArriveInAnyPieces) {
  Bytes stream;
  std::vector<Bytes> sent;
  for (int k = 0; k < 20; ++k) {
    sent.push_back(sample_payload(sample(k)));
    const Bytes f = encode_frame(sent.back());
    stream.insert(stream.end(), f.begin(), f.end());
  }
  FrameDecoder d;
  std::vector<Bytes> got;
  std::mt19937 rng(11);
  for (size_t i = 0; i < stream.size();) {
    const size_t n = std::min(stream.size() - i, size_t(rng() % 50));
    d.feed(stream.data() + i, n, got);
    i += n;
  }
  EXPECT_EQ(got, sent);
  EXPECT_EQ(d.stats().frames, 20);
  EXPECT_EQ(d.stats().corrupt, 0);
}

TEST(SerialCsv, LinesSplitAtNewlinesWithOrWithoutCarriageReturn) {
  LineSplitter s;
  std::vector<std::string> lines;
  const std::string text = "1,2\r\n3,4\n5,";
  s.feed(reinterpret_cast<const uint8_t*>(text.data()), text.size(), lines);
  EXPECT_EQ(lines, (std::vector<std::string>{"1,2", "3,4"}));
  const std::string more = "6\n" + std::string(600, 'x') + "\n7,8\n";
  s.feed(reinterpret_cast<const uint8_t*>(more.data()), more.size(), lines);
  EXPECT_EQ(lines, (std::vector<std::string>{"1,2", "3,4", "5,6", "7,8"}));
  EXPECT_EQ(s.overlong(), 1);
}

TEST(SerialCsv, ParsesSevenNumbersOrSaysWhatIsWrong) {
  std::vector<double> v;
  std::string why;
  ASSERT_TRUE(parse_csv_line("1000, 1.5,-2e-1,0,0.01 ,0,1", 7, v, why)) << why;
  EXPECT_EQ(v, (std::vector<double>{1000, 1.5, -0.2, 0, 0.01, 0, 1}));
  EXPECT_FALSE(parse_csv_line("1000,1.5,x,0,0,0,1", 7, v, why));
  EXPECT_EQ(why, "field 3 is not a number");
  EXPECT_FALSE(parse_csv_line("1000,1.5,2", 7, v, why));
  EXPECT_EQ(why, "has 3 fields, expected 7");
  EXPECT_FALSE(parse_csv_line("1,2,3,4,5,6,7,8", 7, v, why));
  EXPECT_EQ(why, "has more than 7 fields");
  EXPECT_FALSE(parse_csv_line("1,2,3,4,5,6,nan", 7, v, why));
}

// The bytes docs/serial_protocol.md gives as test vectors, computed from the definitions by an
// independent implementation (a few lines of Python), not by this code.
TEST(SerialFrame, TheDocumentsTestVectors) {
  EXPECT_EQ(encode_frame(info_request_payload()),
            (Bytes{0x00, 0x05, 0x03, 0x01, 0x58, 0x7D, 0x00}));
  hid::RawSample s;
  s.counter = 1;
  s.timestamp_us = 1000;
  s.gyro = {16, -16, 0};
  s.accel = {0, 0, 1024};
  s.temperature = 4;
  s.flags = hid::kTemperatureValid;
  const Bytes payload = sample_payload(s);
  EXPECT_EQ(payload, (Bytes{0x01, 0x01, 0x00, 0x01, 0x00, 0xE8, 0x03, 0x00, 0x00, 0x10, 0x00,
                            0xF0, 0xFF, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x04, 0x00,
                            0x00, 0x00, 0x00, 0x00, 0x00, 0x04, 0x08, 0x00, 0x00, 0x00, 0x00}));
  EXPECT_EQ(crc16_ccitt_false(payload.data(), payload.size()), 0xEA82);
  EXPECT_EQ(encode_frame(payload),
            (Bytes{0x00, 0x03, 0x01, 0x01, 0x02, 0x01, 0x03, 0xE8, 0x03, 0x01, 0x02, 0x10, 0x03,
                   0xF0, 0xFF, 0x01, 0x01, 0x01, 0x01, 0x01, 0x01, 0x02, 0x04, 0x01, 0x01, 0x01,
                   0x01, 0x01, 0x03, 0x04, 0x08, 0x01, 0x01, 0x01, 0x03, 0xEA, 0x82, 0x00}));
}

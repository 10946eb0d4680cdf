#include "acquisition/serial_frame.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace forearm::serial {

uint16_t crc16_ccitt_false(const uint8_t* data, size_t size) {
  uint16_t crc = 0xFFFF;
  for (size_t i = 0; i < size; ++i) {
    crc ^= uint16_t(data[i] << 8);
    for (int b = 0; b < 8; ++b)
      crc = (crc & 0x8000) ? uint16_t((crc << 1) ^ 0x1021) : uint16_t(crc << 1);
  }
  return crc;
}

size_t payload_size(uint8_t type) {
  switch (type) {
    case kSampleFrame:
      return kSampleFramePayload;
    case kInfoFrame:
      return hid::kReportSize;
    case kInfoRequest:
      return kInfoRequestPayload;
    default:
      return 0;
  }
}

std::vector<uint8_t> cobs_encode(const uint8_t* data, size_t size) {
  std::vector<uint8_t> out;
  out.reserve(size + size / 254 + 2);
  size_t code_at = out.size();
  out.push_back(0);
  uint8_t code = 1;
  for (size_t i = 0; i < size; ++i) {
    if (data[i] == 0) {
      out[code_at] = code;
      code_at = out.size();
      out.push_back(0);
      code = 1;
      continue;
    }
    out.push_back(data[i]);
    if (++code == 0xFF) {  // a full block of 254 non-zero bytes: no zero implied after it
      out[code_at] = code;
      code_at = out.size();
      out.push_back(0);
      code = 1;
    }
  }
  out[code_at] = code;
  return out;
}

bool cobs_decode(const uint8_t* data, size_t size, std::vector<uint8_t>& out) {
  out.clear();
  size_t i = 0;
  while (i < size) {
    const uint8_t code = data[i];
    if (code == 0 || i + code > size) return false;
    for (size_t k = 1; k < code; ++k) {
      if (data[i + k] == 0) return false;
      out.push_back(data[i + k]);
    }
    i += code;
    if (code != 0xFF && i < size) out.push_back(0);
  }
  return true;
}

std::vector<uint8_t> encode_frame(const std::vector<uint8_t>& payload) {
  std::vector<uint8_t> body = payload;
  const uint16_t crc = crc16_ccitt_false(payload.data(), payload.size());
  body.push_back(uint8_t(crc >> 8));
  body.push_back(uint8_t(crc));
  std::vector<uint8_t> out{0};
  const std::vector<uint8_t> cobs = cobs_encode(body.data(), body.size());
  out.insert(out.end(), cobs.begin(), cobs.end());
  out.push_back(0);
  return out;
}

std::vector<uint8_t> sample_payload(const hid::RawSample& sample, uint8_t report_flags) {
  std::vector<uint8_t> p(kSampleFramePayload);
  p[0] = kSampleFrame;
  p[1] = hid::kProtocolVersion;
  p[2] = report_flags;
  hid::encode_sample(&p[3], sample);
  return p;
}

std::vector<uint8_t> info_payload(const hid::DeviceConfig& config) {
  const hid::Report r = hid::encode_feature_report(config);
  return {r.begin(), r.end()};
}

std::vector<uint8_t> info_request_payload() { return {kInfoRequest, hid::kProtocolVersion}; }

hid::Parsed<SampleFrame> parse_sample_payload(const std::vector<uint8_t>& p,
                                              const hid::DeviceConfig& config) {
  hid::Parsed<SampleFrame> out;
  const auto fail = [&out](hid::ParseError e, std::string why) {
    out.error = e;
    out.reason = std::move(why);
    return out;
  };
  if (p.size() != kSampleFramePayload) {
    return fail(hid::ParseError::kWrongLength, "sample frame is " + std::to_string(p.size()) +
                                                   " bytes, expected " +
                                                   std::to_string(kSampleFramePayload));
  }
  if (p[0] != kSampleFrame)
    return fail(hid::ParseError::kWrongReportId,
                "frame type " + std::to_string(p[0]) + " is not a sample frame");
  if (p[1] != hid::kProtocolVersion) {
    return fail(hid::ParseError::kWrongVersion,
                "sample frame has protocol version " + std::to_string(p[1]) +
                    "; this driver speaks version " + std::to_string(hid::kProtocolVersion));
  }
  out.value.report_flags = p[2];
  out.value.sample = hid::decode_sample(&p[3]);
  const std::string why = hid::sample_out_of_range(out.value.sample, config);
  if (!why.empty()) return fail(hid::ParseError::kValueOutOfRange, "sample frame: " + why);
  return out;
}

void FrameDecoder::feed(const uint8_t* data, size_t size,
                        std::vector<std::vector<uint8_t>>& payloads) {
  for (size_t i = 0; i < size; ++i) {
    if (data[i] == 0) {
      finish(payloads);
    } else if (chunk_.size() < kMaxEncodedFrame) {
      chunk_.push_back(data[i]);
    } else {
      ++dropped_;
    }
  }
}

void FrameDecoder::finish(std::vector<std::vector<uint8_t>>& payloads) {
  const auto corrupt = [this](std::string why) {
    ++stats_.corrupt;
    stats_.last_corrupt = std::move(why);
  };
  if (dropped_ > 0) {
    corrupt(std::to_string(chunk_.size() + dropped_) + " bytes without a frame delimiter");
  } else if (chunk_.empty()) {
    // Two delimiters in a row: every frame starts and ends with one.
  } else if (!cobs_decode(chunk_.data(), chunk_.size(), decoded_)) {
    corrupt("bad COBS encoding in " + std::to_string(chunk_.size()) + " bytes");
  } else if (decoded_.size() < 3) {
    corrupt("frame of " + std::to_string(decoded_.size()) +
            " bytes is too short for a type and a CRC");
  } else {
    const size_t n = decoded_.size() - 2;
    const uint16_t sent = uint16_t((decoded_[n] << 8) | decoded_[n + 1]);
    const uint16_t crc = crc16_ccitt_false(decoded_.data(), n);
    if (sent != crc) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "CRC 0x%04X of a %zu-byte frame, computed 0x%04X", sent, n,
                    crc);
      corrupt(buf);
    } else if (payload_size(decoded_[0]) != 0 && payload_size(decoded_[0]) != n) {
      // The CRC alone would pass a frame whose closing delimiter became 0x01 (COBS then adds a
      // zero, and a CRC without final XOR carries over a trailing zero): the length rules it out.
      corrupt("frame of type " + std::to_string(decoded_[0]) + " is " + std::to_string(n) +
              " bytes, expected " + std::to_string(payload_size(decoded_[0])));
    } else {
      decoded_.resize(n);
      payloads.push_back(decoded_);
      ++stats_.frames;
    }
  }
  chunk_.clear();
  dropped_ = 0;
}

void FrameDecoder::reset() {
  chunk_.clear();
  dropped_ = 0;
}

void LineSplitter::feed(const uint8_t* data, size_t size, std::vector<std::string>& lines) {
  for (size_t i = 0; i < size; ++i) {
    const char c = char(data[i]);
    if (c == '\n') {
      if (too_long_) {
        ++overlong_;
      } else {
        if (!line_.empty() && line_.back() == '\r') line_.pop_back();
        lines.push_back(line_);
      }
      line_.clear();
      too_long_ = false;
    } else if (line_.size() < kMaxLine) {
      line_.push_back(c);
    } else {
      too_long_ = true;
    }
  }
}

void LineSplitter::reset() {
  line_.clear();
  too_long_ = false;
}

bool parse_csv_line(const std::string& line, size_t fields, std::vector<double>& values,
                    std::string& why) {
  values.clear();
  const char* p = line.c_str();
  for (size_t f = 0; f < fields; ++f) {
    while (*p == ' ' || *p == '\t') ++p;
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(p, &end);
    if (end == p || errno == ERANGE || !std::isfinite(v)) {
      why = "field " + std::to_string(f + 1) + " is not a number";
      return false;
    }
    values.push_back(v);
    p = end;
    while (*p == ' ' || *p == '\t') ++p;
    if (f + 1 < fields) {
      if (*p != ',') {
        why = "has " + std::to_string(f + 1) + " fields, expected " + std::to_string(fields);
        return false;
      }
      ++p;
    }
  }
  if (*p != '\0') {
    why = "has more than " + std::to_string(fields) + " fields";
    return false;
  }
  return true;
}

}  // namespace forearm::serial

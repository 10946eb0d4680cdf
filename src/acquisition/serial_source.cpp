#include "acquisition/serial_source.hpp"

#include "bus/clock.hpp"

#include "forearm/imu_sample_t.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace forearm {
namespace {

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g s", s);
  return buf;
}

// At most this many port reads per read() call, so the node gets to publish its status even when
// a backlog is waiting.
constexpr int kMaxReadsPerCall = 16;
// Between two requests for the device info while waiting for it.
constexpr int64_t kInfoRequestPeriodNs = 250000000;

std::string plural(int64_t n, const std::string& what) {
  return std::to_string(n) + " " + what + (n == 1 ? "" : "s");
}

}  // namespace

SerialSource::SerialSource(std::unique_ptr<serial::Port> port, SerialSourceSettings settings)
    : port_(std::move(port)), settings_(std::move(settings)) {
  link_.backoff.initial_s = settings_.backoff_initial_s;
  link_.backoff.max_s = settings_.backoff_max_s;
}

double SerialSource::rate_hz() const {
  return settings_.format == SerialFormat::kCsv ? settings_.csv_rate_hz : double(config_.odr_hz);
}

bool SerialSource::read_info(std::string& error) {
  const std::vector<uint8_t> request = serial::encode_frame(serial::info_request_payload());
  const int64_t end_ns = bus::monotonic_ns() + int64_t(settings_.info_timeout_s * 1e9);
  int64_t next_request_ns = 0;
  std::string last_reason;
  while (bus::monotonic_ns() < end_ns) {
    if (bus::monotonic_ns() >= next_request_ns) {
      if (!port_->write(request.data(), request.size())) {
        error = "cannot write to " + port_->name() + " (to ask for the device info)";
        return false;
      }
      next_request_ns = bus::monotonic_ns() + kInfoRequestPeriodNs;
    }
    bytes_.clear();
    const int64_t wait_ns =
        std::max<int64_t>(0, std::min(next_request_ns, end_ns) - bus::monotonic_ns());
    const serial::ReadStatus st = port_->read(bytes_, int((wait_ns + 999999) / 1000000));
    if (st == serial::ReadStatus::kClosed) {
      error = port_->name() + " closed while waiting for the device info";
      return false;
    }
    payloads_.clear();
    decoder_.feed(bytes_.data(), bytes_.size(), payloads_);
    for (size_t i = 0; i < payloads_.size(); ++i) {
      const auto& p = payloads_[i];
      if (p.empty() || p[0] != serial::kInfoFrame)
        continue;  // samples before the info cannot be read
      const auto parsed = hid::parse_feature_report(p.data(), p.size());
      if (!parsed.ok()) {
        const std::string prefix =
            "feature report: ";  // the HID parser's words; here it is the device info
        const bool has = parsed.reason.rfind(prefix, 0) == 0;
        error = port_->name() +
                ": device info: " + (has ? parsed.reason.substr(prefix.size()) : parsed.reason);
        return false;
      }
      if (!serial_.empty() && parsed.value.serial != serial_) {
        error = port_->name() + " has board '" + parsed.value.serial + "', not '" + serial_ +
                "' seen first";
        return false;
      }
      config_ = parsed.value;
      early_.assign(payloads_.begin() + long(i) + 1,
                    payloads_.end());  // the samples right behind it
      return true;
    }
  }
  error = "no device-info frame from " + port_->name() + " within " +
          seconds(settings_.info_timeout_s) +
          "; is it a forearm board speaking docs/serial_protocol.md (for a board printing CSV "
          "lines use "
          "--serial-format csv), and is --baud right?";
  return false;
}

bool SerialSource::try_open(std::string& error) {
  if (!port_->open(error)) return false;
  decoder_.reset();
  lines_.reset();
  if (settings_.format == SerialFormat::kFrames && !read_info(error)) {
    port_->close();
    return false;
  }
  skip_line_ = true;
  link_.connected = true;
  return true;
}

void SerialSource::start() {
  std::string error;
  if (!try_open(error)) throw std::runtime_error(error);
  if (settings_.format == SerialFormat::kFrames) serial_ = config_.serial;
  device_id_ = !serial_.empty() ? serial_ : "serial:" + port_->name();
  link_.data_received();
}

void SerialSource::on_disconnect(int64_t now_ns) {
  port_->close();
  link_.lost(now_ns, stats_);
}

SourceState SerialSource::read(std::vector<SourceReading>& out, int64_t deadline_ns) {
  if (!link_.connected && link_.reconnect(deadline_ns, clock_, stats_, [this](std::string& error) {
        return try_open(error);
      }) != ReconnectResult::kReconnected)
    return SourceState::kDeviceLost;
  for (const auto& p : early_) handle_payload(p, out);
  early_.clear();
  const size_t before = out.size();
  for (int n = 0; n < kMaxReadsPerCall; ++n) {
    // Wait for data until the deadline; once a sample is in, only take what is already there.
    const int64_t left_ns =
        out.size() > before ? 0 : std::max<int64_t>(0, deadline_ns - bus::monotonic_ns());
    bytes_.clear();
    switch (port_->read(bytes_, int((left_ns + 999999) / 1000000))) {
      case serial::ReadStatus::kData:
        link_.data_received();
        handle_bytes(out);
        continue;
      case serial::ReadStatus::kTimeout:
        if (out.size() == before && left_ns > 0 && bus::monotonic_ns() < deadline_ns) continue;
        return SourceState::kStreaming;
      case serial::ReadStatus::kClosed:
        // The readings already in `out` are good; the node publishes them, then the loss.
        on_disconnect(bus::monotonic_ns());
        return SourceState::kDeviceLost;
    }
  }
  return SourceState::kStreaming;
}

void SerialSource::handle_bytes(std::vector<SourceReading>& out) {
  if (settings_.format == SerialFormat::kFrames) {
    payloads_.clear();
    decoder_.feed(bytes_.data(), bytes_.size(), payloads_);
    for (const auto& p : payloads_) handle_payload(p, out);
  } else {
    text_.clear();
    lines_.feed(bytes_.data(), bytes_.size(), text_);
    for (const auto& line : text_) handle_line(line, out);
  }
}

void SerialSource::handle_payload(const std::vector<uint8_t>& p, std::vector<SourceReading>& out) {
  if (p.empty()) return;
  if (p[0] == serial::kSampleFrame) {
    const auto parsed = serial::parse_sample_payload(p, config_);
    if (!parsed.ok()) {
      ++stats_.bad_samples;
      stats_.last_bad_sample = parsed.reason;
      return;
    }
    append_board_sample(parsed.value.sample, config_, clock_, stats_, out);
  } else if (p[0] == serial::kInfoFrame) {
    // A board may repeat its info (e.g. after its own reset); the ranges in it hold from now on.
    const auto parsed = hid::parse_feature_report(p.data(), p.size());
    if (parsed.ok() && parsed.value.serial == serial_) config_ = parsed.value;
  } else {
    ++stats_.unknown_frames;
  }
}

void SerialSource::handle_line(const std::string& line, std::vector<SourceReading>& out) {
  if (skip_line_) {
    skip_line_ = false;
    return;
  }
  if (line.empty() || line.rfind("t_us", 0) == 0 || line[0] == '#')
    return;  // blank, header, comment
  ++stats_.lines;
  std::string why;
  if (!serial::parse_csv_line(line, 7, values_, why) || values_[0] < 0) {
    ++stats_.bad_lines;
    stats_.last_bad_line =
        "'" + line.substr(0, 60) + "' " + (why.empty() ? "has a negative t_us" : why);
    return;
  }
  const uint32_t t = uint32_t(uint64_t(std::llround(values_[0])));
  // The line's place in the stream, from its time stamp at the nominal rate: lost lines are a gap.
  int64_t steps = 1;
  const uint32_t dt = t - csv_last_t_;
  if (csv_started_ && settings_.csv_rate_hz > 0 && dt < 0x80000000u) {
    steps = std::max<int64_t>(1, std::llround(double(dt) * settings_.csv_rate_hz * 1e-6));
  }
  csv_counter_ = csv_started_ ? uint16_t(csv_counter_ + steps) : 0;
  csv_started_ = true;
  csv_last_t_ = t;
  const hid::Step st = hid::step(clock_, csv_counter_, t, settings_.csv_rate_hz);
  if (st.kind == hid::StepKind::kDuplicate) {
    ++stats_.duplicates;
    return;
  }
  SourceReading r;
  r.imu = imu_sample(settings_.csv_layout, values_.data());
  r.imu.counter = st.counter;
  r.imu.device_time_us = st.time_us;
  if (st.kind == hid::StepKind::kGap) {
    r.flags |= imu_sample_t::FLAG_GAP_BEFORE;
    ++stats_.gaps;
    stats_.missing += st.missing;
  }
  if (st.restarted) ++stats_.restarts;
  out.push_back(std::move(r));
  ++stats_.samples;
}

std::string SerialSource::message() const {
  if (!link_.connected) {
    return link_.retry_message(port_->name() + " went away (end of file, read error or hang-up)");
  }
  std::string m;
  const auto add = [&m](const std::string& part) {
    m += (m.empty() ? "streaming; " : "; ") + part;
  };
  const serial::FrameStats& f = decoder_.stats();
  if (f.corrupt > 0)
    add(plural(f.corrupt, "corrupt frame") + " dropped (last: " + f.last_corrupt + ")");
  if (stats_.bad_samples > 0) {
    add(plural(stats_.bad_samples, "malformed sample frame") +
        " skipped (last: " + stats_.last_bad_sample + ")");
  }
  if (stats_.unknown_frames > 0)
    add(plural(stats_.unknown_frames, "frame") + " of unknown type ignored");
  if (stats_.bad_lines > 0)
    add(plural(stats_.bad_lines, "unreadable line") + " skipped (last: " + stats_.last_bad_line +
        ")");
  if (lines_.overlong() > 0) add(plural(lines_.overlong(), "overlong line") + " skipped");
  for (const std::string& part : describe(stats_)) add(part);
  if (stats_.reconnects > 0) add("reconnected " + plural(stats_.reconnects, "time"));
  return m;
}

}  // namespace forearm

#include "acquisition/hid_source.hpp"

#include "bus/clock.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace forearm {
namespace {

// At most this many reports per read() call, so the node gets to publish its status even when
// a backlog is waiting.
constexpr int kMaxReportsPerRead = 64;

}  // namespace

HidSource::HidSource(std::unique_ptr<hid::Transport> transport, HidSourceSettings settings)
    : transport_(std::move(transport)), settings_(std::move(settings)) {
  link_.backoff.initial_s = settings_.backoff_initial_s;
  link_.backoff.max_s = settings_.backoff_max_s;
}

bool HidSource::try_open(std::string& error) {
  auto info = transport_->open(settings_.device, error);
  if (!info) return false;
  std::vector<uint8_t> bytes;
  std::string why;
  if (!transport_->get_feature_report(hid::kFeatureReportId, bytes, why)) {
    error = "cannot read the feature report of " + to_string(settings_.device) + ": " + why;
    transport_->close();
    return false;
  }
  const auto parsed = hid::parse_feature_report(bytes.data(), bytes.size());
  if (!parsed.ok()) {
    error = "device " + to_string(settings_.device) + ": " + parsed.reason;
    transport_->close();
    return false;
  }
  config_ = parsed.value;
  device_ = *info;
  link_.connected = true;
  return true;
}

void HidSource::start() {
  std::string error;
  if (!try_open(error)) throw std::runtime_error(error);
  // From now on only this board: a reconnect must not silently switch to another one.
  const std::string serial = !config_.serial.empty() ? config_.serial : device_.serial;
  if (settings_.device.serial.empty() && !device_.serial.empty())
    settings_.device.serial = device_.serial;
  device_id_ = !serial.empty() ? serial : "hid:" + to_string(settings_.device);
  link_.data_received();
}

void HidSource::on_disconnect(int64_t now_ns) {
  transport_->close();
  link_.lost(now_ns, stats_);
}

SourceState HidSource::read(std::vector<SourceReading>& out, int64_t deadline_ns) {
  if (!link_.connected) {
    switch (link_.reconnect(deadline_ns, clock_, stats_,
                            [this](std::string& error) { return try_open(error); })) {
      case ReconnectResult::kNotYet:
        return SourceState::kDeviceLost;
      case ReconnectResult::kFailed:
        return transport_->ended() ? SourceState::kFinished : SourceState::kDeviceLost;
      case ReconnectResult::kReconnected:
        return SourceState::kStreaming;
    }
  }
  const size_t before = out.size();
  for (int n = 0; n < kMaxReportsPerRead; ++n) {
    // Wait for the first report until the deadline; then only take what is already there.
    const int64_t left_ns =
        out.size() > before ? 0 : std::max<int64_t>(0, deadline_ns - bus::monotonic_ns());
    const int timeout_ms = int((left_ns + 999999) / 1000000);
    switch (transport_->read(buffer_, timeout_ms)) {
      case hid::ReadStatus::kData:
        link_.data_received();
        handle_report(buffer_, out);
        continue;
      case hid::ReadStatus::kTimeout:
        if (out.size() == before && bus::monotonic_ns() < deadline_ns && left_ns > 0) continue;
        return SourceState::kStreaming;
      case hid::ReadStatus::kDisconnected:
        // The readings already in `out` are good; the node publishes them, then the loss.
        on_disconnect(bus::monotonic_ns());
        return SourceState::kDeviceLost;
      case hid::ReadStatus::kEnded:
        return SourceState::kFinished;
    }
  }
  return SourceState::kStreaming;
}

void HidSource::handle_report(const std::vector<uint8_t>& bytes, std::vector<SourceReading>& out) {
  ++stats_.reports;
  const auto parsed = hid::parse_input_report(bytes.data(), bytes.size(), config_);
  if (!parsed.ok()) {
    ++stats_.malformed;
    stats_.last_malformed = parsed.reason;
    return;
  }
  for (const hid::RawSample& raw : parsed.value.samples)
    append_board_sample(raw, config_, clock_, stats_, out);
}

std::string HidSource::message() const {
  if (!link_.connected) return link_.retry_message();
  std::string m;
  const auto add = [&m](const std::string& part) {
    m += (m.empty() ? "streaming; " : "; ") + part;
  };
  if (stats_.malformed > 0) {
    add(std::to_string(stats_.malformed) + " malformed report" +
        (stats_.malformed == 1 ? "" : "s") + " skipped (last: " + stats_.last_malformed + ")");
  }
  for (const std::string& part : describe(stats_)) add(part);
  if (stats_.reconnects > 0) {
    add("reconnected " + std::to_string(stats_.reconnects) +
        (stats_.reconnects == 1 ? " time" : " times"));
  }
  return m;
}

}  // namespace forearm

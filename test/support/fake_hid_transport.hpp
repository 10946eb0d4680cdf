#pragma once
// A scripted hid::Transport for tests: the test queues input reports, timeouts and unplug
// events, decides whether the feature report can be read and how many opens fail, and can
// inspect the script while the source under test owns the transport. No real time passes
// except what the source itself sleeps (its back-off).

#include "acquisition/hid_report.hpp"
#include "acquisition/hid_transport.hpp"

#include <deque>
#include <memory>
#include <optional>
#include <vector>

namespace forearm::test {

struct FakeHidScript {
  struct Event {
    enum Kind { kReport, kTimeout, kDisconnect } kind = kReport;
    std::vector<uint8_t> bytes;
  };
  std::deque<Event> events;
  std::optional<std::vector<uint8_t>> feature;  // nullopt: GET_REPORT fails
  int failing_opens = 0;                        // the next this many open() calls find no device
  hid::DeviceInfo device{hid::kVendorId, hid::kProductId, "FA055-0001",
                         "forearm lab",  "forearm IMU",   "/dev/fake"};
  int opens = 0;  // open() calls
  int feature_reads = 0;
  bool is_open = false;

  void report(const hid::Report& r) { events.push_back({Event::kReport, {r.begin(), r.end()}}); }
  void bytes(std::vector<uint8_t> b) { events.push_back({Event::kReport, std::move(b)}); }
  void timeout() { events.push_back({Event::kTimeout, {}}); }
  void unplug() { events.push_back({Event::kDisconnect, {}}); }
};

class FakeHidTransport : public hid::Transport {
 public:
  explicit FakeHidTransport(std::shared_ptr<FakeHidScript> script) : s_(std::move(script)) {}

  std::vector<hid::DeviceInfo> enumerate(uint16_t vid, uint16_t pid) override {
    if (s_->device.vendor_id == vid && s_->device.product_id == pid) return {s_->device};
    return {};
  }
  std::optional<hid::DeviceInfo> open(const hid::DeviceSelector& selector,
                                      std::string& error) override {
    ++s_->opens;
    if (s_->failing_opens > 0 || !selector.matches(s_->device)) {
      if (s_->failing_opens > 0) --s_->failing_opens;
      error = "no device " + to_string(selector) + " present";
      return std::nullopt;
    }
    s_->is_open = true;
    return s_->device;
  }
  hid::ReadStatus read(std::vector<uint8_t>& report, int timeout_ms) override {
    if (!s_->is_open) return hid::ReadStatus::kDisconnected;
    if (s_->events.empty()) return hid::ReadStatus::kEnded;
    FakeHidScript::Event e = std::move(s_->events.front());
    s_->events.pop_front();
    switch (e.kind) {
      case FakeHidScript::Event::kTimeout:
        return hid::ReadStatus::kTimeout;
      case FakeHidScript::Event::kDisconnect:
        s_->is_open = false;
        return hid::ReadStatus::kDisconnected;
      default:
        report = std::move(e.bytes);
        return hid::ReadStatus::kData;
    }
  }
  bool get_feature_report(uint8_t id, std::vector<uint8_t>& report, std::string& error) override {
    ++s_->feature_reads;
    if (!s_->feature) {
      error = "broken pipe";
      return false;
    }
    report = *s_->feature;
    return true;
  }
  void close() override { s_->is_open = false; }
  bool ended() const override { return s_->events.empty(); }

 private:
  std::shared_ptr<FakeHidScript> s_;
};

}  // namespace forearm::test

#include "acquisition/lsl_source.hpp"

#include "bus/clock.hpp"
#include "streams/emg_envelope.hpp"
#include "streams/stream_layout.hpp"
#include "lsl/lsl.hpp"

#include "forearm/imu_sample_t.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace forearm {
namespace {

StreamShape stream_shape(const lsl::StreamDescription& d) {
  StreamShape s;
  s.name = d.name;
  s.channel_count = d.channel_count;
  for (const lsl::ChannelInfo& c : d.channels) s.channels.push_back({c.label, c.unit});
  return s;
}

}  // namespace

// One LSL stream, read continuously on its own thread; hands readings to the source.
class LslStreamReader {
 public:
  enum class Kind { kImu, kEmg };

  LslStreamReader(Kind kind, std::string predicate, const LslSourceSettings& settings,
                  LslSource& sink)
      : kind_(kind), predicate_(std::move(predicate)), settings_(settings), sink_(sink) {}

  ~LslStreamReader() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }

  // The first connection, on the caller's thread, so that a missing stream or a bad layout is an
  // error at start.
  void start() {
    const std::vector<lsl::StreamInfo> found = lsl::resolve(predicate_, settings_.first_wait_s);
    if (found.empty()) throw std::runtime_error(not_found_message());
    connect(found[0]);
    thread_ = std::thread([this] { run(); });
  }

  std::string name() const { return name_; }
  double rate_hz() const { return rate_hz_; }
  int64_t gaps() const { return gaps_; }
  bool lost() const { return lost_; }
  std::string error() const {
    std::lock_guard<std::mutex> l(mutex_);
    return error_;
  }
  std::string message() const {
    std::lock_guard<std::mutex> l(mutex_);
    return message_;
  }

 private:
  const char* what() const { return kind_ == Kind::kImu ? "IMU" : "EMG"; }

  std::string not_found_message() const {
    std::string seen;
    for (const lsl::StreamInfo& i : lsl::resolve_all(0.5)) {
      const lsl::StreamDescription d = i.describe();
      seen += (seen.empty() ? "" : ", ") + ("name='" + d.name + "' type='" + d.type + "'");
    }
    return std::string("no LSL stream matching ") + predicate_ + " (the " + what() +
           " stream) within " + std::to_string(int(std::lround(settings_.first_wait_s))) +
           " s; streams seen: " + (seen.empty() ? std::string("none") : seen) +
           " (forearm-acquire --list --source lsl lists them)";
  }

  void set_message(const std::string& m) {
    std::lock_guard<std::mutex> l(mutex_);
    message_ = m;
  }

  void connect(const lsl::StreamInfo& info) {
    auto inlet = std::make_unique<lsl::Inlet>(info, 360.0, false);
    const lsl::StreamDescription d = inlet->full_info(5.0).describe();
    if (d.format == lsl::ChannelFormat::kString || d.format == lsl::ChannelFormat::kUndefined) {
      throw std::runtime_error("LSL stream '" + d.name + "': channel format " +
                               lsl::to_string(d.format) +
                               " is not numeric (expected float32, double64 or an integer format)");
    }
    const StreamShape shape = stream_shape(d);
    if (kind_ == Kind::kImu) {
      imu_layout_ = imu_layout(shape, settings_.imu_profile ? &*settings_.imu_profile : nullptr);
    } else {
      emg_layout_ = emg_layout(shape, settings_.emg_profile ? &*settings_.emg_profile : nullptr);
      if (emg_layout_.raw) {
        try {
          for (auto& e : envelope_) e = make_emg_envelope(emg_layout_.envelope, d.nominal_rate_hz);
        } catch (const std::invalid_argument& e) {
          throw std::runtime_error("LSL stream '" + d.name + "': raw sEMG envelope: " + e.what());
        }
      }
    }
    // The clock offset first (its first estimate takes a few round trips), the data last: a
    // device's app may start pushing when the data connection opens, and those samples would
    // wait in the inlet meanwhile.
    time_correction_s_ = inlet->time_correction(5.0);
    inlet->open(5.0);
    epoch_offset_s_ = lsl::epoch_minus_local_clock_s();
    next_refresh_ns_ = bus::monotonic_ns() + kRefreshNs;
    inlet_ = std::move(inlet);
    name_ = d.name;
    rate_hz_ = d.nominal_rate_hz;
    lost_ = false;
    set_message(std::string("streaming ") + what() + " from LSL stream '" + d.name +
                "' (source_id '" + d.source_id + "', " + lsl::to_string(d.format) + ", " +
                (d.nominal_rate_hz > 0 ? std::to_string(int(std::lround(d.nominal_rate_hz))) + " Hz"
                                       : std::string("irregular rate")) +
                ")");
  }

  void run() {
    std::vector<double> values, stamps;
    std::vector<SourceReading> readings;
    while (!stop_) {
      try {
        if (!inlet_) {
          const std::vector<lsl::StreamInfo> found =
              lsl::resolve(predicate_, settings_.resolve_period_s);
          if (!found.empty()) connect(found[0]);
          continue;
        }
        values.clear();
        stamps.clear();
        const lsl::PullStatus status = inlet_->pull_chunk(values, stamps, 0.05);
        readings.clear();
        convert(values, stamps, readings);
        if (!readings.empty()) sink_.deliver(readings);
        if (status == lsl::PullStatus::kLost) {
          inlet_.reset();
          lost_ = true;
          set_message("LSL stream '" + name_ + "' lost; waiting for a stream matching " +
                      predicate_);
          sink_.wake();
          continue;
        }
        if (bus::monotonic_ns() >= next_refresh_ns_) refresh_clock();
      } catch (const std::exception& e) {
        {
          std::lock_guard<std::mutex> l(mutex_);
          error_ = e.what();
        }
        sink_.wake();
        return;
      }
    }
  }

  // liblsl updates its estimate in the background; the call returns the latest at once. The
  // wall clock may be stepped (NTP), so the epoch offset is measured again too.
  void refresh_clock() {
    next_refresh_ns_ = bus::monotonic_ns() + kRefreshNs;
    try {
      time_correction_s_ = inlet_->time_correction(0.1);
    } catch (const std::runtime_error&) {
      // keep the last estimate: a loss is noticed by the next pull
    }
    epoch_offset_s_ = lsl::epoch_minus_local_clock_s();
  }

  void convert(const std::vector<double>& values, const std::vector<double>& stamps,
               std::vector<SourceReading>& out) {
    const size_t channels = size_t(inlet_->channel_count());
    for (size_t k = 0; k < stamps.size(); ++k) {
      const double* v = values.data() + k * channels;
      const double t = stamps[k];
      const double host_s = t + time_correction_s_;  // this host's LSL clock
      SourceReading r;
      r.imu.device_time_us = std::llround(t * 1e6);
      r.host_utime = std::llround((host_s + epoch_offset_s_) * 1e6);
      if (rate_hz_ > 0 && have_last_ && host_s - last_host_s_ > 1.5 / rate_hz_) {
        r.flags |= imu_sample_t::FLAG_GAP_BEFORE;
        ++gaps_;
      }
      have_last_ = true;
      last_host_s_ = host_s;
      if (kind_ == Kind::kImu) {
        const int64_t counter = counter_++;
        r.imu = imu_sample(imu_layout_, v);
        r.imu.device_time_us = std::llround(t * 1e6);
        r.imu.counter = counter;
      } else {
        r.has_imu = false;
        const std::array<double, 2> u = emg_values(emg_layout_, v);
        r.emg_v = {u[0], u[1]};
        if (emg_layout_.raw) {
          for (size_t i = 0; i < 2; ++i) r.emg_v[i] = emg_envelope_step(envelope_[i], u[i]);
        }
      }
      out.push_back(std::move(r));
    }
  }

  static constexpr int64_t kRefreshNs = 1'000'000'000;

  Kind kind_;
  std::string predicate_;
  const LslSourceSettings& settings_;
  LslSource& sink_;
  std::unique_ptr<lsl::Inlet> inlet_;
  ImuLayout imu_layout_;
  EmgLayout emg_layout_;
  std::array<EmgEnvelopeState, 2> envelope_{};
  std::string name_;
  double rate_hz_ = 0.0;
  double time_correction_s_ = 0.0, epoch_offset_s_ = 0.0;
  int64_t next_refresh_ns_ = 0;
  int64_t counter_ = 0;
  bool have_last_ = false;
  double last_host_s_ = 0.0;
  std::atomic<int64_t> gaps_{0};
  std::atomic<bool> lost_{false};
  std::atomic<bool> stop_{false};
  mutable std::mutex mutex_;
  std::string message_, error_;
  std::thread thread_;
};

LslSource::LslSource(LslSourceSettings settings) : settings_(std::move(settings)) {
  if (settings_.imu_predicate.empty() && settings_.emg_predicate.empty()) {
    throw std::invalid_argument(
        "--source lsl needs an IMU or an EMG stream (--lsl-imu or --lsl-emg)");
  }
}

LslSource::~LslSource() {
  readers_.clear();  // their threads deliver into this object: stop them first
}

void LslSource::start() {
  if (!settings_.imu_predicate.empty()) {
    readers_.push_back(std::make_unique<LslStreamReader>(
        LslStreamReader::Kind::kImu, settings_.imu_predicate, settings_, *this));
  }
  if (!settings_.emg_predicate.empty()) {
    readers_.push_back(std::make_unique<LslStreamReader>(
        LslStreamReader::Kind::kEmg, settings_.emg_predicate, settings_, *this));
  }
  for (auto& r : readers_) r->start();
  device_id_ = "lsl:" + readers_.front()->name();
  rate_hz_ = readers_.front()->rate_hz();
}

void LslSource::deliver(std::vector<SourceReading>& readings) {
  {
    std::lock_guard<std::mutex> l(mutex_);
    for (SourceReading& r : readings) pending_.push_back(std::move(r));
  }
  cv_.notify_one();
}

void LslSource::wake() { cv_.notify_one(); }

SourceState LslSource::read(std::vector<SourceReading>& out, int64_t deadline_ns) {
  {
    std::unique_lock<std::mutex> l(mutex_);
    const int64_t wait_ns = deadline_ns - bus::monotonic_ns();
    if (pending_.empty() && wait_ns > 0) cv_.wait_for(l, std::chrono::nanoseconds(wait_ns));
    for (SourceReading& r : pending_) out.push_back(std::move(r));
    pending_.clear();
  }
  for (const auto& r : readers_) {
    const std::string e = r->error();
    if (!e.empty()) throw std::runtime_error(e);
  }
  for (const auto& r : readers_) {
    if (r->lost()) return SourceState::kDeviceLost;
  }
  return SourceState::kStreaming;
}

std::string LslSource::message() const {
  std::string m;
  for (const auto& r : readers_) {
    if (r->lost()) return r->message();  // the loss is what a person needs to hear
    m += (m.empty() ? "" : "; ") + r->message();
  }
  return m;
}

int64_t LslSource::device_gaps() const {
  int64_t n = 0;
  for (const auto& r : readers_) n += r->gaps();
  return n;
}

}  // namespace forearm

#include "lab/recorder.hpp"

#include "bus/lcm_connection.hpp"
#include "bus/shutdown.hpp"

#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

namespace forearm::lab {
namespace {

struct PendingEvent {
  int64_t timestamp_us;
  std::string channel;
  std::vector<uint8_t> data;
};

class Recorder {
 public:
  explicit Recorder(const RecorderSettings& s)
      : s_(s), log_(s.path, "w"), lcm_(bus::open_lcm(s.lcm_url)) {
    if (!log_.good()) throw std::runtime_error("cannot write the log '" + s.path + "'");
    bus::subscribe_raw(*lcm_, s.channel_regex, &Recorder::on_message, this);
  }

  RecorderReport run() {
    std::thread writer(&Recorder::write_loop, this);
    while (!bus::shutdown_requested()) lcm_->handleTimeout(50);
    // Take what has already arrived, then let the writer finish.
    while (lcm_->handleTimeout(0) > 0) {}
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_one();
    writer.join();
    std::fflush(log_.getFilePtr());
    return report_;
  }

 private:
  void on_message(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    const auto* bytes = static_cast<const uint8_t*>(rbuf->data);
    std::lock_guard<std::mutex> lock(mutex_);
    const double unwritten_mb = double(unwritten_bytes_) / (1 << 20);
    if (unwritten_mb > s_.max_unwritten_mb) {
      ++report_.dropped;
      return;
    }
    queue_.push_back(
        {rbuf->recv_utime, channel, std::vector<uint8_t>(bytes, bytes + rbuf->data_size)});
    unwritten_bytes_ += rbuf->data_size;
    wake_.notify_one();
  }

  void write_loop() {
    auto last_flush = std::chrono::steady_clock::now();
    std::deque<PendingEvent> batch;
    while (true) {
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait_for(lock, std::chrono::duration<double>(s_.flush_period_s),
                       [&] { return stopping_ || !queue_.empty(); });
        batch.swap(queue_);
        for (const auto& e : batch) unwritten_bytes_ -= int64_t(e.data.size());
        if (batch.empty() && stopping_) return;
      }
      for (PendingEvent& e : batch) {
        lcm::LogEvent event{};
        event.eventnum = report_.events;
        event.timestamp = e.timestamp_us;
        event.channel = e.channel;
        event.datalen = int32_t(e.data.size());
        event.data = e.data.data();
        if (log_.writeEvent(&event) != 0)
          throw std::runtime_error("cannot write to the log '" + s_.path + "'");
        ++report_.events;
        report_.bytes += int64_t(e.data.size());
      }
      batch.clear();
      const auto now = std::chrono::steady_clock::now();
      if (now - last_flush > std::chrono::duration<double>(s_.flush_period_s)) {
        std::fflush(log_.getFilePtr());
        last_flush = now;
      }
    }
  }

  RecorderSettings s_;
  lcm::LogFile log_;
  std::unique_ptr<lcm::LCM> lcm_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<PendingEvent> queue_;
  int64_t unwritten_bytes_ = 0;
  bool stopping_ = false;
  RecorderReport report_;
};

}  // namespace

RecorderReport run_recorder(const RecorderSettings& settings) {
  Recorder recorder(settings);
  return recorder.run();
}

}  // namespace forearm::lab

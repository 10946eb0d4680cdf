#pragma once
// A process test's own connection to its isolated bus, handled on a background thread, so the
// test can watch the nodes while they run and send them commands. Subscribe on lcm() (with
// bus::subscribe) before start(). The handlers run on that thread and take the mutex given here,
// as does wait_for() while it checks its condition. Declare it as the last member of the class
// whose handlers it calls: it is then destroyed first, and its thread has stopped before the
// data the handlers write goes.

#include <lcm/lcm-cpp.hpp>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

namespace forearm::test {

class BackgroundBus {
 public:
  BackgroundBus(const std::string& url, std::string prefix, std::mutex& mutex);
  ~BackgroundBus();
  BackgroundBus(const BackgroundBus&) = delete;
  BackgroundBus& operator=(const BackgroundBus&) = delete;

  lcm::LCM& lcm() { return *lcm_; }
  void start();
  // A CONTROL_CMD with this command and source on <prefix>CONTROL_CMD; returns its utime.
  int64_t command(int8_t what, const std::string& source);

  // Polls `pred` under the mutex every 10 ms until it holds (true) or timeout_s has passed.
  template <class Pred>
  bool wait_for(Pred pred, double timeout_s) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < end) {
      {
        std::lock_guard<std::mutex> l(mutex_);
        if (pred()) return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }

 private:
  std::string prefix_;
  std::mutex& mutex_;
  std::unique_ptr<lcm::LCM> lcm_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace forearm::test

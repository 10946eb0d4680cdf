#pragma once
// What forearm-acquire publishes (IMU with its receive time, EMG, ACQUIRE_STATUS), collected on a
// thread of the test's own from before the process starts until finish(): the shared listener of
// the source process tests (HID, the hidapi double, serial). A board thread of the test may look
// at it while it runs, under `mutex`.

#include "bus/clock.hpp"
#include "bus/lcm_connection.hpp"

#include "forearm/acquire_status_t.hpp"
#include "forearm/emg_sample_t.hpp"
#include "forearm/imu_sample_t.hpp"

#include <lcm/lcm-cpp.hpp>

#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace forearm::test {

class AcquireListener {
 public:
  AcquireListener(const std::string& url, const std::string& prefix) : lcm_(bus::open_lcm(url)) {
    bus::subscribe(*lcm_, prefix + "IMU", &AcquireListener::on_imu, this);
    bus::subscribe(*lcm_, prefix + "EMG", &AcquireListener::on_emg, this);
    bus::subscribe(*lcm_, prefix + "ACQUIRE_STATUS", &AcquireListener::on_status, this);
    thread_ = std::thread([this] {
      while (!stop_) lcm_->handleTimeout(20);
    });
  }
  ~AcquireListener() { finish(); }

  void finish() {
    if (thread_.joinable()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the last messages in flight
      stop_ = true;
      thread_.join();
    }
  }

  bool wait_for_status(double timeout_s) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < end) {
      {
        std::lock_guard<std::mutex> l(mutex);
        if (!status.empty()) return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }

  void on_imu(const lcm::ReceiveBuffer*, const std::string&, const imu_sample_t* m) {
    std::lock_guard<std::mutex> l(mutex);
    imu.push_back(*m);
    imu_received_us.push_back(bus::host_utime());
  }
  void on_emg(const lcm::ReceiveBuffer*, const std::string&, const emg_sample_t* m) {
    std::lock_guard<std::mutex> l(mutex);
    emg.push_back(*m);
  }
  void on_status(const lcm::ReceiveBuffer*, const std::string&, const acquire_status_t* m) {
    std::lock_guard<std::mutex> l(mutex);
    status.push_back(*m);
  }

  std::mutex mutex;
  std::vector<imu_sample_t> imu;
  std::vector<int64_t> imu_received_us;  // host time each IMU message arrived here
  std::vector<emg_sample_t> emg;
  std::vector<acquire_status_t> status;

 private:
  std::unique_ptr<lcm::LCM> lcm_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace forearm::test

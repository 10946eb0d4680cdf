#include "support/background_bus.hpp"

#include "bus/clock.hpp"
#include "bus/lcm_connection.hpp"

#include "forearm/control_cmd_t.hpp"

namespace forearm::test {

BackgroundBus::BackgroundBus(const std::string& url, std::string prefix, std::mutex& mutex)
    : prefix_(std::move(prefix)), mutex_(mutex), lcm_(bus::open_lcm(url)) {}

BackgroundBus::~BackgroundBus() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void BackgroundBus::start() {
  thread_ = std::thread([this] {
    while (!stop_) lcm_->handleTimeout(20);
  });
}

int64_t BackgroundBus::command(int8_t what, const std::string& source) {
  control_cmd_t m{};
  m.utime = bus::host_utime();
  m.command = what;
  m.source = source;
  lcm_->publish(prefix_ + "CONTROL_CMD", &m);
  return m.utime;
}

}  // namespace forearm::test

#pragma once
// A real executable run on a thread of the test (run_command with its time limit), so that a
// test can start several nodes, work the bus meanwhile, and signal them by pid. A process still
// running when its Background goes out of scope is asked to stop (SIGTERM, as a supervisor
// would) instead of being waited for until its time limit: a test ends when its checks are done.

#include "support/run_command.hpp"

#include <signal.h>

#include <atomic>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

namespace forearm::test {

class Background {
 public:
  Background(std::vector<std::string> argv, double timeout_s) {
    CommandOptions o;
    o.timeout_s = timeout_s;
    o.actions.push_back({0.0, [this](int pid) { pid_ = pid; }});
    thread_ = std::thread([this, argv, o] {
      result_ = run_command(argv, o);
      done_ = true;
    });
  }
  ~Background() {
    if (thread_.joinable() && !done_ && pid_ > 0) kill(pid_, SIGTERM);
    join();
  }
  Background(const Background&) = delete;
  Background& operator=(const Background&) = delete;
  // The process id once it has started (0 if it did not within 5 s).
  int pid() const {
    for (int i = 0; i < 500 && pid_ == 0; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    return pid_;
  }
  // Waits for the process to end (by itself, a signal or the time limit).
  const CommandResult& join() {
    if (thread_.joinable()) thread_.join();
    return result_;
  }

 private:
  std::atomic<int> pid_{0};
  std::atomic<bool> done_{false};
  CommandResult result_;
  std::thread thread_;
};

}  // namespace forearm::test

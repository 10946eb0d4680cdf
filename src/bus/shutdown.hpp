#pragma once
// SIGINT/SIGTERM as a flag that node loops poll, so every node finishes its last message,
// flushes its files and exits 0 when asked to stop.

#include <atomic>
#include <csignal>

namespace forearm::bus {

inline std::atomic<bool>& shutdown_flag() {
  static std::atomic<bool> flag{false};
  return flag;
}

inline void install_shutdown_handler() {
  struct sigaction sa {};
  sa.sa_handler = [](int) { shutdown_flag().store(true); };
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

inline bool shutdown_requested() { return shutdown_flag().load(); }

}  // namespace forearm::bus

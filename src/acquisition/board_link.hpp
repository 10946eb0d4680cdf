#pragma once
// When a lost device (an unplugged HID board, a vanished serial port) is tried again: first after
// `initial_s`, then after twice as long each time, up to `max_s`, so a board that comes back is
// found within a fraction of a second while one that stays away costs almost nothing. One home
// for the rule both board sources follow.

#include "bus/clock.hpp"

#include <algorithm>
#include <cstdint>

namespace forearm {

struct ReconnectBackoff {
  double initial_s = 0.1;
  double max_s = 2.0;
  double current_s = 0.0;   // the wait before the next try, for the status text
  int64_t next_try_ns = 0;  // CLOCK_MONOTONIC

  void lost(int64_t now_ns) {
    current_s = initial_s;
    next_try_ns = now_ns + int64_t(current_s * 1e9);
  }
  void try_failed(int64_t now_ns) {
    current_s = std::min(2.0 * current_s, max_s);
    next_try_ns = now_ns + int64_t(current_s * 1e9);
  }
  // Sleeps towards the next try, not past `deadline_ns`; true when it is time to try.
  bool wait_for_try(int64_t deadline_ns) const {
    if (bus::monotonic_ns() >= next_try_ns) return true;
    bus::sleep_until_monotonic_ns(std::min(next_try_ns, deadline_ns));
    return bus::monotonic_ns() >= next_try_ns;
  }
};

}  // namespace forearm

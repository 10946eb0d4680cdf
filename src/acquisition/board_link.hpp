#pragma once
// The link to a board, as both board sources (HID and serial) keep it: whether it is up, when a
// lost board is tried again, why the last try failed and how long its data has been missing.
// One home for the reconnect rule: first after `initial_s`, then after twice as long each time,
// up to `max_s`, so a board that comes back is found within a fraction of a second while one that
// stays away costs almost nothing; the outage is handed to the board's clock
// (hid::mark_interruption) so the samples after it are timed across the gap.

#include "acquisition/board_sample.hpp"
#include "acquisition/hid_sample_clock.hpp"
#include "bus/clock.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <string>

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

enum class ReconnectResult { kNotYet, kFailed, kReconnected };

struct BoardLink {
  ReconnectBackoff backoff;
  bool connected = false;
  int64_t last_data_ns = 0;     // host time of the last data, to size an outage
  std::string last_open_error;  // of the last failed try, for the status text

  void data_received() { last_data_ns = bus::monotonic_ns(); }

  void lost(int64_t now_ns, BoardSampleStats& stats) {
    connected = false;
    ++stats.disconnects;
    backoff.lost(now_ns);
    last_open_error.clear();
  }

  // Waits towards the next try (not past deadline_ns), then calls open(error), which returns true
  // once the board is open again (and sets `connected`).
  template <typename Open>
  ReconnectResult reconnect(int64_t deadline_ns, hid::SampleClock& clock, BoardSampleStats& stats,
                            Open&& open) {
    if (!backoff.wait_for_try(deadline_ns)) return ReconnectResult::kNotYet;
    const int64_t now = bus::monotonic_ns();
    if (!open(last_open_error)) {
      backoff.try_failed(bus::monotonic_ns());
      return ReconnectResult::kFailed;
    }
    ++stats.reconnects;
    hid::mark_interruption(clock, (now - last_data_ns) / 1000);
    return ReconnectResult::kReconnected;
  }

  // "disconnected: retrying in 0.4 s[; <what>][; last attempt: <error>]".
  std::string retry_message(const std::string& what = "") const {
    char wait[32];
    std::snprintf(wait, sizeof wait, "%g s", backoff.current_s);
    std::string m = std::string("disconnected: retrying in ") + wait;
    if (!what.empty()) m += "; " + what;
    if (!last_open_error.empty()) m += "; last attempt: " + last_open_error;
    return m;
  }
};

}  // namespace forearm

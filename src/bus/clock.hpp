#pragma once
// Host clocks. utime (µs since the epoch) stamps messages, as LCM tools expect; the monotonic
// clock paces loops and measures intervals, because wall time can jump.

#include <cstdint>
#include <ctime>

namespace forearm::bus {

inline int64_t host_utime() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return int64_t(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}

inline int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return int64_t(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

// Sleeps until an absolute monotonic deadline; pacing by absolute deadlines keeps a loop free
// of cumulative drift however long each iteration takes.
inline void sleep_until_monotonic_ns(int64_t deadline_ns) {
  timespec ts{};
  ts.tv_sec = deadline_ns / 1000000000;
  ts.tv_nsec = deadline_ns % 1000000000;
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0) {
  }
}

}  // namespace forearm::bus

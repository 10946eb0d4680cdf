#pragma once
// Host clocks. utime (µs since the epoch) stamps messages, as LCM tools expect; the monotonic
// clock paces loops and measures intervals, because wall time can jump.

#include <cstdint>
#include <ctime>
#include <string>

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

// The monotonic clock in seconds, for deadlines and timeouts of the nodes' loops.
inline double monotonic_s() { return double(monotonic_ns()) * 1e-9; }

// Sleeps until an absolute monotonic deadline; pacing by absolute deadlines keeps a loop free
// of cumulative drift however long each iteration takes.
inline void sleep_until_monotonic_ns(int64_t deadline_ns) {
  timespec ts{};
  ts.tv_sec = deadline_ns / 1000000000;
  ts.tv_nsec = deadline_ns % 1000000000;
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0) {}
}

// The local wall time now as strftime(format) gives it, e.g. "%Y-%m-%d" for folder names.
inline std::string local_time_text(const char* format) {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  localtime_r(&now, &tm);
  char buf[64];
  return std::string(buf, std::strftime(buf, sizeof buf, format, &tm));
}

// The UTC wall time now as ISO 8601, "2026-03-14T09:26:53Z": the creation stamp in files
// (calibration files), readable anywhere whatever the local time zone.
inline std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  return std::string(buf, std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm));
}

}  // namespace forearm::bus

#pragma once
// Reading an lcm-logger log event by event, with an error naming the file when it cannot be
// opened, and an account of where the log stopped being readable.
// The format is LCM's (per event, big-endian: magic 0xEDA1DA01, event number, timestamp,
// channel length, data length, channel, data); the logs themselves are written with
// lcm::LogFile. It is read here rather than with lcm::LogFile because LCM 1.3.1's reader says
// "no more events" alike at a clean end and at damage, also drops the intact event just before
// damaged bytes, prints to stderr, and would allocate whatever a corrupt length asks for.
// The magic's one check, starts_with_lcm_log_magic, comes with this header from
// common/lcm_log_magic.hpp, where noise/ (which may not depend on bus/) finds it too.

#include "common/lcm_log_magic.hpp"

#include <cstdint>
#include <cstdio>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>

namespace forearm::bus {

struct LogEvent {
  int64_t timestamp_us;
  const std::string* channel;
  const void* data;
  int32_t size;
};

// How far a log was read. Events are numbered from 1 in messages, as everywhere else.
struct LogEnd {
  int64_t events = 0;        // intact events read
  int64_t intact_bytes = 0;  // offset just past the last intact event
  int64_t file_bytes = 0;
  std::string damage;  // empty when the log ended cleanly; otherwise what and where, one line
  bool damaged() const { return !damage.empty(); }
};

// Pull reader: next() yields intact events in order and stops for good at the first damage.
class LogReader {
 public:
  explicit LogReader(const std::string& path);  // throws std::runtime_error naming the file
  ~LogReader();
  LogReader(const LogReader&) = delete;
  LogReader& operator=(const LogReader&) = delete;

  // The next intact event (valid until the next call), or nullptr at the end or the damage.
  const LogEvent* next();
  // The caller found the last event unusable (e.g. it does not decode): stop there and say so.
  void stop_at_bad_event(const std::string& why);
  const LogEnd& end() const { return end_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  std::string channel_;
  std::string data_;
  LogEvent current_{};
  int64_t last_start_ = 0;  // offset where the last event returned started
  bool done_ = false;
  LogEnd end_;
};

// Calls `on_event` for each intact event in order; returns the number of events read.
inline int64_t for_each_log_event(const std::string& path,
                                  const std::function<void(const LogEvent&)>& on_event) {
  LogReader reader(path);
  while (const LogEvent* e = reader.next()) on_event(*e);
  return reader.end().events;
}

// Decodes one event as message type T; false when the bytes are not a T.
template <typename T>
bool decode(const LogEvent& e, T& out) {
  return out.decode(e.data, 0, e.size) == e.size;
}

}  // namespace forearm::bus

#pragma once
// Reading an lcm-logger log event by event, with an error naming the file when it cannot be
// opened. LCM's reader stops at the first truncated or corrupt event; the count of events read
// and the file size let a caller say how much was recovered.

#include <lcm/lcm-cpp.hpp>

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>

namespace forearm::bus {

struct LogEvent {
  int64_t timestamp_us;
  const std::string* channel;
  const void* data;
  int32_t size;
};

// Calls `on_event` for each event in order; returns the number of events read.
inline int64_t for_each_log_event(const std::string& path,
                                  const std::function<void(const LogEvent&)>& on_event) {
  lcm::LogFile log(path, "r");
  if (!log.good()) throw std::runtime_error("cannot open LCM log '" + path + "'");
  int64_t n = 0;
  while (const lcm::LogEvent* e = log.readNextEvent()) {
    on_event(LogEvent{e->timestamp, &e->channel, e->data, e->datalen});
    ++n;
  }
  return n;
}

// Decodes one event as message type T; false when the bytes are not a T.
template <typename T>
bool decode(const LogEvent& e, T& out) {
  return out.decode(e.data, 0, e.size) == e.size;
}

}  // namespace forearm::bus

#pragma once
// forearm-record: records the bus into a standard LCM event log, the format lcm-logger writes
// and lcm-logplayer and every LCM log reader read.
//
// Why not lcm-logger itself: LCM 1.3.1 queues at most 30 messages per subscription and
// lcm-logger keeps that default, so a logger descheduled for ~7 ms during a 1 kHz session (IMU,
// truth, orientation and set-point: four messages a millisecond) silently drops messages. The
// recorder subscribes with room for 10 s and writes from a thread of its own, so neither a busy
// CPU nor a slow disk loses data; what it cannot keep (beyond max_unwritten_mb) it counts.

#include <cstdint>
#include <string>

namespace forearm::lab {

struct RecorderSettings {
  std::string lcm_url;
  std::string channel_regex = ".*";
  std::string path;             // the log file to write (overwritten)
  double flush_period_s = 0.1;  // how much a crash can cost
  double max_unwritten_mb = 200;
};

struct RecorderReport {
  int64_t events = 0;
  int64_t bytes = 0;
  int64_t dropped = 0;  // only when more than max_unwritten_mb waited for the disk
};

// Records until SIGINT/SIGTERM (bus::shutdown_requested()); writes every event received before
// that, then closes the file. Throws std::runtime_error naming the file or the bus on failure.
RecorderReport run_recorder(const RecorderSettings& settings);

}  // namespace forearm::lab

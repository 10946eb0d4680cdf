#pragma once
// What a session's log says happened: samples published and received, gaps, the set-point
// range. Computed from the recorded log after the run, so the summary describes what was kept.

#include "bus/channels.hpp"
#include "common/quaternion.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <map>
#include <string>

namespace forearm::lab {

struct SessionSummary {
  int64_t events = 0;
  std::map<std::string, int64_t> events_per_channel;
  int64_t imu_logged = 0;
  // Summed over the session's sources and trackers (one per protocol block), each from its last
  // ACQUIRE_STATUS / TRACKER_STATUS; -1 if none was logged.
  int64_t imu_published = -1;
  int64_t tracker_received = -1;
  int64_t tracker_gaps = -1;
  int64_t tracker_missing = -1;
  int64_t setpoints = 0;
  int64_t active_setpoints = 0;
  Vec2 phi_min_rad = Vec2::Constant(INFINITY);
  Vec2 phi_max_rad = Vec2::Constant(-INFINITY);
  int64_t undecodable = 0;  // events on our channels that did not decode
  int64_t dropped() const {
    return imu_published >= 0 && tracker_received >= 0 ? imu_published - tracker_received : -1;
  }
};

SessionSummary summarize_session_log(const std::string& log_path, const bus::Channels& channels);

// A human-readable block for the terminal, and the same as JSON for the session folder.
std::string format_summary(const SessionSummary& s);
std::string summary_json(const SessionSummary& s);

// The summary's lines about the session folder's other records: a latency file's set-point to
// frame figures ("" when it has none), and a manifest block record's outcome and results (and
// its guided training's, which are not results).
std::string format_latency_line(const std::string& label, const nlohmann::json& latency);
std::string format_block_lines(const nlohmann::json& block_record);

}  // namespace forearm::lab

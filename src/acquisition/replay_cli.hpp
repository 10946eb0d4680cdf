#pragma once
// forearm-acquire's replay options (--replay FILE, --speed, --replay-channel, --export-csv,
// --xdf-stream, --device-profile) and
// what they build: the replay source, or an export of the recording's IMU samples to CSV. Kept
// out of the app so the option handling and its error texts are tested directly.

#include "acquisition/replay_source.hpp"
#include "acquisition/sample_source.hpp"
#include "bus/node_options.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>
#include <string>

namespace forearm {

struct ReplayCliOptions {
  // --replay: an lcm-logger log, a CSV or an XDF file (told apart by content / extension)
  std::string file;
  double speed = 1.0;      // --speed: 1 real time, 0 as fast as possible
  std::string channel;     // --replay-channel: IMU channel in the log; empty: <prefix>IMU
  std::string export_csv;  // --export-csv: write the IMU samples to this CSV instead of the bus
  XdfStreamSettings xdf;   // --xdf-stream, --device-profile: an XDF recording's IMU stream
};

void add_replay_options(CLI::App& app, ReplayCliOptions& options);

// The log channel to read: --replay-channel, else the node's own IMU channel (so that
// --channel-prefix RIG2_ reads RIG2_IMU from a RIG2 log).
std::string replay_imu_channel(const ReplayCliOptions& options, const bus::NodeOptions& node);

// Throws std::invalid_argument when --replay / --export-csv do not fit the chosen --source.
void check_replay_options(const ReplayCliOptions& options, const std::string& source_kind);

// The replay source; sets *motion_name from the log's IMU_TRUTH, if it has one. Throws with the
// file (and line or event) named when the recording cannot be replayed.
std::unique_ptr<SampleSource> make_replay_source(const ReplayCliOptions& options,
                                                 const bus::NodeOptions& node,
                                                 std::string* motion_name);

// --export-csv: writes the CSV, prints what was written to `out` and any damage of the log to
// `err` as a warning; returns the exit code (0, also for a damaged log that was partly exported).
int run_replay_export(const ReplayCliOptions& options, const bus::NodeOptions& node, std::FILE* out,
                      std::FILE* err);

// After a replay: where a damaged log stopped, as a warning on `err` (nothing when it was whole
// or when `source` is not a replay).
void report_replay_end(const SampleSource& source, std::FILE* err);

}  // namespace forearm

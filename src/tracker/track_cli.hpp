#pragma once
// forearm-track's options and what they build: the tracker node's settings (filter, alignment,
// control scheme, prosthesis model, calibration file, live calibration) or, with --replay, an
// offline replay of a recording; and the run of either. Kept next to the node so the mapping
// and its error texts are tested directly.

#include "tracker/offline_replay.hpp"
#include "tracker/tracker_node.hpp"

#include <CLI/CLI.hpp>

#include <optional>
#include <string>

namespace forearm {

struct TrackCliOptions {
  TrackerNodeSettings node;  // the options that map one to one bind here
  std::string filter = "euler";
  std::string q_sb = "1,0,0,0";
  double limit_deg = 90.0;
  double stale_ms = 50.0;
  double emg_stale_ms = 100.0;
  bool no_bias_estimation = false;
  std::string replay_input, replay_output;  // --replay, --out
  std::string xdf_stream, device_profile;
  double activate_after_s = 2.0;
  bool position = false, no_zupt = false;
  std::string scheme = "imu", emg_config, prosthesis = "instantaneous";
  double prosthesis_tau_s = 0.1, prosthesis_hz = 3.0, prosthesis_max_speed_deg_s = 0.0;
  std::string calibration_in;  // --calibration
};

void add_track_options(CLI::App& app, TrackCliOptions& options);

// The node's settings; reads --emg-config and --calibration (errors name the file and field)
// and says which calibration is in use in startup_note. Throws std::invalid_argument naming the
// option for values CLI11 cannot check.
TrackerNodeSettings tracker_node_settings(const TrackCliOptions& options);

// With --replay: the offline replay of `node`'s tracker (--out required); without: none, and
// --out is refused.
std::optional<OfflineReplaySettings> offline_replay_settings(const TrackCliOptions& options,
                                                             const TrackerNodeSettings& node);

// forearm-track: the offline replay, or the node until stopped; prints what it did. Returns the
// exit code.
int run_track(const TrackCliOptions& options);

}  // namespace forearm

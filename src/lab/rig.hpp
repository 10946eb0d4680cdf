#pragma once
// A rig file (rig.toml, docs/rig.md): which PC of the lab runs which node, the participant's and
// the conductor's monitors, the IMU source and the LCM URL the PCs share. `forearm-lab --rig
// FILE --host NAME` reads it on each PC and runs that PC's part. Parsed and checked here without
// a bus, so every mistake in a file is one line naming the file, the key and what was expected,
// before anything starts.
//
// The layouts forearm-lab can run: the session's nodes (record, track, acquire, task, and the
// simulated participant and lsl-out when used) on one PC, the session host, whose lab owns the
// session (folder, log, manifest, protocol); the viz on that PC or on a second one, the display
// host, whose lab only runs the viz the session host asks for and ends with the session.

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace forearm::lab {

struct RigHost {
  std::string name;
  std::vector<std::string> nodes;  // of kRigNodes
  std::string address;             // the lab NIC's address, for people (docs/rig.md)
};

// forearm-viz's display options ([display]; lab_cli's --fullscreen, --monitor, …).
struct RigDisplay {
  bool fullscreen = false;
  std::optional<int> monitor, panel_monitor, msaa;
  std::optional<std::pair<int, int>> panel_position;
};

struct Rig {
  std::string file;  // as given, for messages
  std::string name;
  std::string lcm_url;
  std::string channel_prefix;
  std::string source;                    // forearm-acquire --source; "" when not set
  std::vector<std::string> source_args;  // more forearm-acquire options
  std::vector<RigHost> hosts;            // in the file's order
  RigDisplay display;
  std::string session_host;  // the host that runs record, track, acquire, task
  std::string viz_host;      // the host that runs viz; "" for none
};

// The node names a rig file may place.
inline const std::vector<std::string> kRigNodes = {"record", "track",       "acquire", "task",
                                                   "viz",    "participant", "lsl-out"};

// The rig in `text`, checked; `file` names it in the errors. Throws std::invalid_argument with
// one line "FILE: KEY: expected …" (or "FILE:LINE:COLUMN: …" for TOML syntax).
Rig parse_rig(const std::string& text, const std::string& file);
Rig load_rig(const std::string& path);

// The host this PC is: `name`, or in a one-host rig that host when `name` is empty. Throws
// std::invalid_argument naming the rig's hosts.
const RigHost& rig_host(const Rig& rig, const std::string& name);

// [display] as forearm-viz options.
std::vector<std::string> rig_display_args(const RigDisplay& display);

}  // namespace forearm::lab

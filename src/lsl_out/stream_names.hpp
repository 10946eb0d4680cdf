#pragma once
// What forearm's LSL outlets are called (forearm-lsl-out; docs/lsl.md). The names carry the
// channel prefix, so two rigs on one LAN are told apart in LabRecorder; the source ids are
// built from the rig id (default: the hostname) and the prefix only, never from a process id,
// so a restarted forearm-lsl-out is the same stream to LabRecorder and its inlets reconnect.
// Header-only: forearm-lab writes these names into the manifest without linking liblsl.

#include <unistd.h>

#include <string>

namespace forearm::lsl_out {

struct StreamName {
  std::string name, type, source_id;
};

struct StreamNames {
  StreamName setpoints, orientation, markers;
};

// The hostname, the default rig id.
inline std::string this_host() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0 || buf[0] == '\0') return "localhost";
  return buf;
}

inline StreamNames stream_names(const std::string& channel_prefix, const std::string& rig_id) {
  const auto one = [&](const char* what, const char* type) {
    return StreamName{channel_prefix + "forearm-" + what, type,
                      "forearm:" + rig_id + ":" + channel_prefix + what};
  };
  return {one("setpoints", "Setpoints"), one("orientation", "MoCap"), one("markers", "Markers")};
}

}  // namespace forearm::lsl_out

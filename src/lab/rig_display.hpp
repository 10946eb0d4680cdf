#pragma once
// The display host's forearm-lab in a rig across PCs (docs/rig.md): it owns nothing of the
// session. It waits on LAB_STATUS for the session host's lab, runs the viz of each block that
// lab announces (viz_arguments of that block, with this PC's display options; restarted after a
// crash like the session host's viz), counts the tracker's set-points it hears and echoes the
// newest (rig_link.hpp: the round trip), and exits when the session ends. Its viz's frames,
// latency files and questionnaire answers go to <session_root>/<session>-<host>/ on this PC.

#include "lab/lab_settings.hpp"

#include <string>

namespace forearm::lab {

// Runs until the session host's lab says the session ended (0), SIGINT/SIGTERM (0), the session
// host falls silent for `silent_after_s` (3) or the viz fails beyond max_restarts (2).
int run_rig_display(const LabSettings& settings, const std::string& host,
                    double silent_after_s = 10.0);

}  // namespace forearm::lab

#pragma once
// forearm-lab's session: starts forearm-record, forearm-track, forearm-viz and forearm-acquire for
// one session folder, forwards their output, notices a node that dies, and stops everything in
// order — source first, recorder last — so the log holds every sample and the final status of
// every node. The log is written as session.lcmlog.partial and renamed to session.lcmlog only
// after it has been read back whole.
//
// Three kinds of session: the scripted demo run; one TAC task (--task); a study protocol
// (protocol.hpp), run block by block in one session folder with one log: each block gets its own
// tracker, viz, source, task runner (and simulated participant), an alignment block the
// tracker's guided alignment, whose result the later blocks' trackers use.
//
// What the session settles is written as it happens: alignment.json (each accepted ALIGNMENT),
// calibration.json (each CALIBRATION), the manifest after every block and every restart. A node
// that crashes is restarted where that is safe — the viz (display only), the IMU source (the
// tracker freezes the set-point across the gap and wants a new activation), a simulated
// participant — up to max_restarts times per block, and the manifest records it; a crash of the
// tracker (control state), the task runner (the results) or the recorder (the log) ends the
// session. forearm-lsl-out (--lsl-out) runs for the whole session, like the recorder, and is
// restarted like the viz: its streams keep their source ids, so LabRecorder reconnects.
//
// The manifest's "source" (and each protocol block's) records what the session asked for and
// heard: the source kinds and device ids from ACQUIRE_STATUS, and whether the samples were
// simulated (session_source.hpp).
//
// The parts, each in its own file: block_plan (which blocks, their folders, every node's command
// line), supervisor (the child processes; restart and stop rules), alignment_driver (ALIGN_START
// attempts; alignment.json and calibration.json), manifest (the manifest document and its
// writes), session_bus (what the lab hears and sends). lab_session.cpp composes them.

#include "lab/lab_settings.hpp"

namespace forearm::lab {

// Runs one session; returns the process exit code (0 on success). Prints progress with a
// "[lab]" prefix and the summary at the end.
int run_lab_session(const LabSettings& settings);

}  // namespace forearm::lab

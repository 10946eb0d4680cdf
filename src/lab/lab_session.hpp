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

#include "bus/node_options.hpp"
#include "lab/protocol.hpp"

#include <nlohmann/json.hpp>

#include <optional>

#include <string>
#include <vector>

namespace forearm::lab {

struct LabSettings {
  bus::NodeOptions bus;
  std::string session_root = "sessions";
  std::string label = "demo";
  std::string bin_dir;  // where the forearm-* executables are

  // The scripted run (forwarded to the nodes).
  double rate_hz = 100.0;
  double motion_s = 8.0;
  double rest_s = 1.5;
  std::string q_sb = "1,0,0,0";
  // The sensor's calibration file (forearm-calibrate --out), given to every tracker. A live
  // calibration during the session (CALIBRATE_START) is saved as calibration-live.json in the
  // session folder, and the later blocks' trackers use that instead.
  std::string calibration_file;
  std::string integrator = "euler";
  bool activate = true;  // send ACTIVATE once the tracker tracks (during the rest)

  // A TAC task run by forearm-task instead of the scripted motion (the source then streams until
  // the task is done, a static forearm unless acquire_args say otherwise); the session ends when
  // the task does. Results in <session>/tac/.
  std::string task;                       // "": the scripted run; cursor | prosthesis | single_dof
  std::string device = "imu";             // imu | emg4 | mouse (the viz's pointer)
  std::string participant_id, group;      // a participant's sessions go to <root>/<id>/<date>/
  std::vector<std::string> task_args;     // more forearm-task options, e.g. --runs 1 --autostart
  std::vector<std::string> acquire_args;  // more forearm-acquire options, e.g. --source=hid
  // The IMU source asked for (session_source.hpp: choose_session_source), for the manifest's
  // "source" next to what the session heard; acquire_args carry it to forearm-acquire.
  std::string source = "sim";
  // A simulated participant (forearm-participant) does the task with the device (mouse, emg4).
  bool simulated_participant = false;
  std::vector<std::string> participant_args;  // e.g. --day 2 --seed 7

  // A study protocol instead of one task: its blocks in one session folder (task, device and
  // the task options above are then the blocks'). day: the long-term protocol's day (also the
  // simulated participant's training day unless participant_args say otherwise).
  std::optional<Protocol> protocol;
  int day = 0;
  int runs_override = 0, trials_override = 0;  // > 0: shorten every task block (pilot, CI)
  nlohmann::json participant_info =
      nlohmann::json::object();        // metadata (protocol's participant_fields)
  int max_restarts = 3;                // per restartable node and block
  double alignment_timeout_s = 120.0;  // per attempt; 3 attempts

  // forearm-lsl-out for the whole session: set-points, orientation and task events as LSL
  // outlets for LabRecorder (README "Recording forearm with LabRecorder").
  bool lsl_out = false;

  bool viz = true;
  bool headless = false;  // forced on when there is no display
  double frame_every_s = 0.5;

  double startup_timeout_s = 10.0;
};

// Runs one session; returns the process exit code (0 on success). Prints progress with a
// "[lab]" prefix and the summary at the end.
int run_lab_session(const LabSettings& settings);

}  // namespace forearm::lab

#pragma once
// What one forearm-lab session is asked to do: the kind of session (scripted demo, one TAC task,
// a study protocol), its participant, its source and the nodes' options. Its own header so the
// session's parts (block_plan, manifest, …) and forearm-lab's options (lab_cli) share it without
// the session runner.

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
  // The participant's four-channel sEMG config (forearm-track --emg-config) when it is not the
  // one in their folder (lab/emg_config_keeper.hpp: which file a tracker starts with).
  std::string emg_config_file;
  std::string filter = "euler";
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
      nlohmann::json::object();  // metadata (protocol's participant_fields)
  // The protocol's training (§6.3.1 guided training before a block's test, the long-term
  // protocol's training list): false skips it (--no-training). With a simulated participant a
  // simulated conductor places training_targets targets (< 0: the block's number), then starts
  // the test (tac/training_conductor.hpp).
  bool training = true;
  int training_targets = -1;
  int max_restarts = 3;                // per restartable node and block
  double alignment_timeout_s = 120.0;  // per attempt; 3 attempts

  // forearm-lsl-out for the whole session: set-points, orientation and task events as LSL
  // outlets for LabRecorder (docs/sessions.md, "Recording forearm with LabRecorder").
  bool lsl_out = false;

  // The questionnaire asked on the operator panel before/after a protocol's blocks (a shipped
  // instrument's name, or a file; "none" for none): answers in <session>/questionnaire.jsonl.
  // Asked of a participant (not a simulated one) when the panel is shown; the block then ends
  // when the conductor has pressed Done on the parts after it.
  std::string questionnaire = "thesis_appendix_a";

  bool viz = true;
  bool headless = false;  // forced on when there is no display
  // forearm-viz's display options for a windowed run (--fullscreen, --monitor N,
  // --panel-monitor N, --panel-position X,Y), passed on as given.
  std::vector<std::string> display_args;
  double frame_every_s = 0.5;

  double startup_timeout_s = 10.0;

  // A rig across PCs (--rig FILE --host NAME; rig.hpp, docs/rig.md): this PC's host, the host
  // that owns the session (runs record, track, acquire, task) and the one that runs the viz. On
  // the session host with the viz elsewhere, the lab asks that PC's lab for each block's viz on
  // LAB_STATUS instead of starting one; on the display host it only runs the viz (rig_display).
  std::string rig_file, rig_host, rig_session_host, rig_viz_host;
  bool rig_remote_viz() const { return !rig_viz_host.empty() && rig_viz_host != rig_session_host; }
  bool rig_display_role() const { return !rig_host.empty() && rig_host != rig_session_host; }
};

}  // namespace forearm::lab

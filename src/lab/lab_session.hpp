#pragma once
// forearm-lab's session: starts forearm-record, forearm-track, forearm-viz and forearm-acquire for
// one session folder, forwards their output, notices a node that dies (names it, stops the
// rest, fails), and stops everything in order — source first, recorder last — so the log holds
// every sample and the final status of every node. The log is written as
// session.lcmlog.partial and renamed to session.lcmlog only after it has been read back whole.
// What the tracker settles during the session is written as it happens: alignment.json (each
// accepted ALIGNMENT), calibration.json (each CALIBRATION); the viz's latency figures
// (latency.json) go into the manifest at the end.

#include "bus/node_options.hpp"

#include <string>
#include <vector>

namespace forearm::lab {

struct LabSettings {
  bus::NodeOptions bus;
  std::string session_root = "sessions";
  std::string label = "demo";
  std::string bin_dir;               // where the forearm-* executables are

  // The scripted run (forwarded to the nodes).
  double rate_hz = 100.0;
  double motion_s = 8.0;
  double rest_s = 1.5;
  std::string q_sb = "1,0,0,0";
  std::string integrator = "euler";
  bool activate = true;              // send ACTIVATE once the tracker tracks (during the rest)

  // A TAC task run by forearm-task instead of the scripted motion (the source then streams until
  // the task is done, a static forearm unless acquire_args say otherwise); the session ends when
  // the task does. Results in <session>/tac/.
  std::string task;                       // "": the scripted run; cursor | prosthesis | single_dof
  std::string device = "imu";             // imu | emg4 | mouse (the viz's pointer)
  std::string participant_id, group;      // a participant's sessions go to <root>/<id>/<date>/
  std::vector<std::string> task_args;     // more forearm-task options, e.g. --runs 1 --autostart
  std::vector<std::string> acquire_args;  // more forearm-acquire options, e.g. --source hid
  // A simulated participant (forearm-participant) does the task with the device (mouse, emg4).
  bool simulated_participant = false;
  std::vector<std::string> participant_args;  // e.g. --day 2 --seed 7

  bool viz = true;
  bool headless = false;             // forced on when there is no display
  double frame_every_s = 0.5;

  double startup_timeout_s = 10.0;
};

// Runs one session; returns the process exit code (0 on success). Prints progress with a
// "[lab]" prefix and the summary at the end.
int run_lab_session(const LabSettings& settings);

}  // namespace forearm::lab

#pragma once
// forearm-task's node: runs one TAC session (tac_runner.hpp) on the bus. SETPOINT in (from the
// tracker for imu / emg4, from the viz's mouse for mouse: the other source is ignored so the two
// never mix); CONTROL_CMD in (the operator panel's task:start / pause / resume / abort, see
// bus/task_commands.hpp). Out: TASK_STATE on every change and at state_rate_hz, TRIAL_RESULT per
// finished trial, CONTROL_CMD (source kTaskSource) for what the runner asks of the tracker
// (ACTIVATE / DEACTIVATE, SET_DOF, SET_SETPOINT). Each trial is written to the results folder
// (tac_results.hpp) before it is published, so a crash keeps every finished trial; SIGINT/SIGTERM
// aborts the running trial (kept as aborted) and ends the session.
// With `training` the node begins in the runner's training phase (§6.3.1): the conductor's
// "training:target" commands place its targets, "task:start" (Start test) ends it; its trials
// go to <results>/training (TacTrainingWriter) and into the log as TASK_STATE, never into the
// results or TRIAL_RESULT.

#include "bus/node_options.hpp"
#include "tac/tac_results.hpp"
#include "tac/tac_runner.hpp"

#include <string>
#include <vector>

namespace forearm::task {

inline constexpr const char* kTaskSource = "forearm-task";

struct TaskNodeSettings {
  bus::NodeOptions bus;
  TacSchedule schedule;
  TacRunnerSettings runner;
  TacSessionInfo info;      // info.device is set from runner.device
  std::string results_dir;  // created; must not hold results already
  bool autostart = false;   // start without the operator's task:start (not with training)
  bool training = false;    // a training phase before the test
  std::vector<ScheduledTarget> training_list;  // the training's own targets, placed first
  double state_rate_hz = 30.0;                 // TASK_STATE while nothing changes
  double duration_s = 0.0;                     // 0: until the session is done or SIGINT/SIGTERM
  double linger_s = 0.5;                       // keep announcing "done" this long before exiting
};

struct TaskNodeReport {
  int trials = 0;  // finished, aborted included
  int successes = 0;
  int timeouts = 0;
  int aborted = 0;
  bool done = false;  // the schedule ran to its end (not stopped, not aborted early)
  TrainingTally training;
  std::string results_dir;
};

// Throws std::runtime_error naming the folder if the results cannot be written.
TaskNodeReport run_task_node(const TaskNodeSettings& settings);

}  // namespace forearm::task

#pragma once
// forearm-task's options and what they build: the schedule (a saved one, a preset of Table 5.1
// from a seed, or a day of the long-term protocol, optionally shortened), the node's settings
// with the default session id and results folder, and the run. Kept next to the node so the
// mapping is tested directly.

#include "task/task_node.hpp"

#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>

namespace forearm::task {

struct TaskCliOptions {
  TaskNodeSettings node;  // the options that map one to one bind here
  std::string task_name = "cursor", device = "imu", schedule_path, write_schedule;
  std::string results_root = "sessions";
  uint64_t seed = 1;
  int runs = 0, trials_per_run = 0;   // 0: the preset's
  double dwell_s = 0, timeout_s = 0;  // 0: the preset's
  int long_term_day = 0;              // 0: not the long-term protocol
  std::string long_term_list = "test";
  std::string training_schedule;  // --training-schedule: long-term or a schedule file
};

void add_task_options(CLI::App& app, TaskCliOptions& options);

// The schedule the options choose; throws naming the file, or what a preset cannot be.
TacSchedule task_schedule(const TaskCliOptions& options);

// The node's settings for `schedule`: the device, the training's own list (--training-schedule:
// the long-term day's training list, cut like the test list, or a file's targets), and the
// session id and results folder (<results-root>/<participant>/<date>/<time>-<task>-<device>)
// unless given. Throws naming the option when the training list does not fit the schedule.
TaskNodeSettings task_node_settings(const TaskCliOptions& options, TacSchedule schedule);

// forearm-task: writes the schedule (--write-schedule) or runs the session; prints what it did.
// Returns the exit code.
int run_task(const TaskCliOptions& options);

}  // namespace forearm::task

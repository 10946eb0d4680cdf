// forearm-task: the TAC task runner (thesis §5.5). Runs one task's schedule with one input
// device over the bus and writes the session's results as the trials happen.

#include "bus/cli.hpp"
#include "bus/clock.hpp"
#include "bus/shutdown.hpp"
#include "study/tac_schedule.hpp"
#include "task/task_node.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <ctime>
#include <filesystem>
#include <stdexcept>
#include <string>

using namespace forearm;

int main(int argc, char** argv) {
  CLI::App app{
      "forearm-task: the TAC task runner. Shows the targets of a schedule one by one on "
      "TASK_STATE (forearm-viz draws them), steps each trial with the set-points on "
      "SETPOINT, switches control off after every trial, and writes every finished trial "
      "to the results folder at once (trials.jsonl, trials.csv, trajectories/).",
      "forearm-task"};
  app.footer(
      "Examples:\n"
      "  forearm-task --task cursor --device imu --participant P01 --group able-bodied\n"
      "      (Table 5.1's cursor schedule, seed 1; the operator panel's Start begins it; results "
      "in\n"
      "       sessions/P01/<date>/<time>-cursor-imu/)\n"
      "  forearm-task --task prosthesis --runs 1 --trials-per-run 4 --autostart --break-s 5\n"
      "  forearm-task --task cursor --seed 7 --write-schedule cursor-seed7.json   # then exit\n"
      "  forearm-task --long-term-day 3 --long-term-list training --device imu --participant P05\n"
      "  forearm-task --schedule cursor-seed7.json --device mouse --results "
      "/data/P03/cursor-mouse\n"
      "The same saved schedule gives every device and participant the same targets.\n");
  task::TaskNodeSettings s;
  bus::add_node_options(app, s.bus);
  std::string task_name = "cursor", device = "imu", schedule_path, write_schedule;
  std::string results_root = "sessions";
  uint64_t seed = 1;
  int runs = 0, trials_per_run = 0;
  double dwell_s = 0, timeout_s = 0;
  app.add_option("--task", task_name,
                 "cursor | prosthesis | single_dof: Table 5.1's preset schedule "
                 "from --seed (ignored with --schedule)")
      ->capture_default_str()
      ->check(CLI::IsMember({"cursor", "prosthesis", "single_dof"}));
  app.add_option("--schedule", schedule_path, "a saved schedule (JSON) to run instead of a preset");
  app.add_option("--seed", seed, "seed of the preset schedule")->capture_default_str();
  app.add_option("--runs", runs,
                 "preset: number of runs (default: Table 5.1's 3); long-term: the day's first runs")
      ->check(CLI::Range(1, 100));
  app.add_option("--trials-per-run", trials_per_run,
                 "preset: trials per run, origin targets included (default: Table 5.1's)")
      ->check(CLI::Range(1, 1000));
  app.add_option("--dwell-s", dwell_s, "preset: dwell in the target (default 1 s)")
      ->check(CLI::PositiveNumber);
  app.add_option("--timeout-s", timeout_s, "preset: trial timeout (default 15 s)")
      ->check(CLI::PositiveNumber);
  int long_term_day = 0;
  std::string long_term_list = "test";
  app.add_option(
         "--long-term-day", long_term_day,
         "the long-term protocol's list of this day (§5.5.3: 45 prosthesis configurations in "
         "3 runs of 15), from --seed; instead of --task")
      ->check(CLI::Range(1, 1000));
  app.add_option("--long-term-list", long_term_list, "which list of the day: training | test")
      ->capture_default_str()
      ->check(CLI::IsMember({"training", "test"}));
  app.add_option("--write-schedule", write_schedule, "write the schedule to this file and exit");
  app.add_option("--device", device,
                 "input device: imu (click starts) | emg4 (first EMG activity "
                 "starts) | mouse (first movement starts)")
      ->capture_default_str()
      ->check(CLI::IsMember({"imu", "emg4", "mouse"}));
  app.add_option("--participant", s.info.participant_id, "participant id")->capture_default_str();
  app.add_option("--group", s.info.group, "participant group, e.g. able-bodied, prosthesis-user");
  app.add_option("--session-id", s.info.session_id,
                 "session id (default: <participant>-<date>-<time>)");
  app.add_option(
      "--results", s.results_dir,
      "results folder (default: <results-root>/<participant>/<date>/<time>-<task>-<device>)");
  app.add_option("--results-root", results_root, "where default results folders go")
      ->capture_default_str();
  app.add_flag("--autostart", s.autostart,
               "start at once instead of waiting for the operator's Start");
  app.add_option("--break-s", s.runner.break_s,
                 "break between runs: seconds, or < 0 to wait for the operator's Resume")
      ->capture_default_str();
  app.add_option("--interval-s", s.runner.interval_s, "pause between trials, s")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 60.0));
  app.add_option("--first-movement-deg", s.runner.metrics.first_movement_deg,
                 "first-movement threshold of the metrics (distance from the trial's home)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--duration-s", s.duration_s,
                 "stop after this long (default: when the schedule is done)")
      ->check(CLI::PositiveNumber);
  s.info.participant_id = "P00";

  return bus::run_main(app, argc, argv, [&] {
    if (!schedule_path.empty()) {
      s.schedule = load_schedule(schedule_path);
    } else if (long_term_day > 0) {
      const LongTermDay day = forearm::long_term_day(seed, long_term_day);
      s.schedule = long_term_list == "training" ? day.training : day.test;
      // A shortened day (a pilot, CI): the first runs and trials of the day's list, unchanged.
      if (runs > 0 && runs < int(s.schedule.runs.size())) s.schedule.runs.resize(runs);
      if (trials_per_run > 0)
        for (TacRun& run : s.schedule.runs)
          if (trials_per_run < int(run.targets.size())) run.targets.resize(trials_per_run);
    } else {
      const TacTask task = parse_tac_task(task_name);
      ScheduleSettings g = task == TacTask::kCursor       ? cursor_preset(seed)
                           : task == TacTask::kProsthesis ? prosthesis_preset(seed)
                                                          : single_dof_preset(seed);
      if (runs > 0) g.runs = runs;
      if (trials_per_run > 0) g.trials_per_run = trials_per_run;
      if (dwell_s > 0) g.dwell_s = dwell_s;
      if (timeout_s > 0) g.timeout_s = timeout_s;
      s.schedule =
          generate_schedule(g);  // validates: e.g. an odd --trials-per-run with origin targets
    }
    if (!write_schedule.empty()) {
      save_schedule(s.schedule, write_schedule);
      std::printf("forearm-task: wrote %s (%s)\n", write_schedule.c_str(),
                  schedule_id(s.schedule).c_str());
      return 0;
    }
    s.runner.device = parse_tac_device(device);
    const std::string task = to_string(s.schedule.task);
    if (s.info.session_id.empty())
      s.info.session_id = s.info.participant_id + "-" + bus::local_time_text("%Y%m%d-%H%M%S");
    if (s.results_dir.empty())
      s.results_dir = fmt::format("{}/{}/{}/{}-{}-{}", results_root, s.info.participant_id,
                                  bus::local_time_text("%Y-%m-%d"), bus::local_time_text("%H%M%S"),
                                  task, device);
    bus::install_shutdown_handler();
    std::fprintf(stderr, "forearm-task: %s with %s, schedule %s, results in %s%s\n", task.c_str(),
                 device.c_str(), schedule_id(s.schedule).c_str(), s.results_dir.c_str(),
                 s.autostart ? "" : "; waiting for the operator's Start");
    const task::TaskNodeReport r = task::run_task_node(s);
    std::printf(
        "forearm-task: %d trials (%d successes, %d timeouts, %d aborted)%s; results in %s\n",
        r.trials, r.successes, r.timeouts, r.aborted, r.done ? "" : ", stopped before the end",
        r.results_dir.c_str());
    return 0;
  });
}

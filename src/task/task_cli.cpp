#include "task/task_cli.hpp"

#include "bus/cli.hpp"
#include "bus/clock.hpp"
#include "bus/shutdown.hpp"
#include "tac/tac_schedule.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <map>
#include <stdexcept>

namespace forearm::task {

void add_task_options(CLI::App& app, TaskCliOptions& o) {
  bus::add_node_options(app, o.node.bus);
  app.add_option("--task", o.task_name,
                 "cursor | prosthesis | single_dof: Table 5.1's preset schedule "
                 "from --seed (ignored with --schedule)")
      ->capture_default_str()
      ->check(CLI::IsMember({"cursor", "prosthesis", "single_dof"}));
  app.add_option("--schedule", o.schedule_path,
                 "a saved schedule (JSON) to run instead of a preset");
  app.add_option("--seed", o.seed, "seed of the preset schedule")->capture_default_str();
  app.add_option("--runs", o.runs,
                 "preset: number of runs (default: Table 5.1's 3); long-term: the day's first runs")
      ->check(CLI::Range(1, 100));
  app.add_option("--trials-per-run", o.trials_per_run,
                 "preset: trials per run, origin targets included (default: Table 5.1's)")
      ->check(CLI::Range(1, 1000));
  app.add_option("--dwell-s", o.dwell_s, "preset: dwell in the target (default 1 s)")
      ->check(CLI::PositiveNumber);
  app.add_option("--timeout-s", o.timeout_s, "preset: trial timeout (default 15 s)")
      ->check(CLI::PositiveNumber);
  app.add_option(
         "--long-term-day", o.long_term_day,
         "the long-term protocol's list of this day (§5.5.3: 45 prosthesis configurations in "
         "3 runs of 15), from --seed; instead of --task")
      ->check(CLI::Range(1, 1000));
  app.add_option("--long-term-list", o.long_term_list, "which list of the day: training | test")
      ->capture_default_str()
      ->check(CLI::IsMember({"training", "test"}));
  app.add_option("--write-schedule", o.write_schedule, "write the schedule to this file and exit");
  app.add_option("--device", o.device,
                 "input device: imu (click starts) | emg4 (first EMG activity "
                 "starts) | mouse (first movement starts)")
      ->capture_default_str()
      ->check(CLI::IsMember({"imu", "emg4", "mouse"}));
  app.add_option("--participant", o.node.info.participant_id, "participant id")
      ->capture_default_str();
  app.add_option("--group", o.node.info.group,
                 "participant group, e.g. able-bodied, prosthesis-user");
  app.add_option("--session-id", o.node.info.session_id,
                 "session id (default: <participant>-<date>-<time>)");
  app.add_option(
      "--results", o.node.results_dir,
      "results folder (default: <results-root>/<participant>/<date>/<time>-<task>-<device>)");
  app.add_option("--results-root", o.results_root, "where default results folders go")
      ->capture_default_str();
  app.add_flag("--autostart", o.node.autostart,
               "start at once instead of waiting for the operator's Start");
  app.add_flag("--training", o.node.training,
               "a training phase first (thesis 6.3.1): free control, the conductor places targets "
               "(training:target), nothing counted; the conductor's Start test ends it");
  app.add_option(
      "--training-schedule", o.training_schedule,
      "training: a list of its own placed first, one after another: long-term (the "
      "--long-term-day's training list, thesis 5.5.3) or a schedule file; implies --training");
  app.add_option("--training-radius-deg", o.node.runner.training_radius_deg,
                 "training: the radius of a cursor target the conductor places")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 90.0));
  app.add_option("--break-s", o.node.runner.break_s,
                 "break between runs: seconds, or < 0 to wait for the operator's Resume")
      ->capture_default_str();
  app.add_option("--interval-s", o.node.runner.interval_s, "pause between trials, s")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 60.0));
  app.add_option("--first-movement-deg", o.node.runner.metrics.first_movement_deg,
                 "first-movement threshold of the metrics (distance from the trial's home)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--clutch", o.node.runner.metrics.clutch,
                 "who may switch control during a trial: one-activation-per-trial (thesis 5.5: "
                 "the participant's second click is ignored) or free")
      ->transform(CLI::CheckedTransformer(std::map<std::string, ClutchRule>{
          {"one-activation-per-trial", ClutchRule::kOneActivationPerTrial},
          {"free", ClutchRule::kFree}}))
      ->default_str("one-activation-per-trial");
  app.add_option("--duration-s", o.node.duration_s,
                 "stop after this long (default: when the schedule is done)")
      ->check(CLI::PositiveNumber);
  o.node.info.participant_id = "P00";  // set after --participant, so its help prints no default
}

namespace {

// A shortened day (a pilot, CI): the first runs and trials of the day's list, unchanged.
TacSchedule cut(TacSchedule schedule, const TaskCliOptions& o) {
  if (o.runs > 0 && o.runs < int(schedule.runs.size())) schedule.runs.resize(o.runs);
  if (o.trials_per_run > 0)
    for (TacRun& run : schedule.runs)
      if (o.trials_per_run < int(run.targets.size())) run.targets.resize(o.trials_per_run);
  return schedule;
}

std::vector<ScheduledTarget> training_list(const TaskCliOptions& o, const TacSchedule& test) {
  if (o.training_schedule.empty()) return {};
  TacSchedule list;
  if (o.training_schedule == "long-term") {
    if (o.long_term_day < 1)
      throw std::invalid_argument("--training-schedule long-term: give --long-term-day N");
    list = cut(long_term_day(o.seed, o.long_term_day).training, o);
  } else {
    list = load_schedule(o.training_schedule);
  }
  if (list.task != test.task)
    throw std::invalid_argument("--training-schedule " + o.training_schedule + ": a " +
                                to_string(list.task) + " list for a " + to_string(test.task) +
                                " test");
  std::vector<ScheduledTarget> targets;
  for (const TacRun& run : list.runs)
    targets.insert(targets.end(), run.targets.begin(), run.targets.end());
  return targets;
}

}  // namespace

TacSchedule task_schedule(const TaskCliOptions& o) {
  if (!o.schedule_path.empty()) return load_schedule(o.schedule_path);
  if (o.long_term_day > 0) {
    const LongTermDay day = long_term_day(o.seed, o.long_term_day);
    return cut(o.long_term_list == "training" ? day.training : day.test, o);
  }
  const TacTask task = parse_tac_task(o.task_name);
  ScheduleSettings g = task == TacTask::kCursor       ? cursor_preset(o.seed)
                       : task == TacTask::kProsthesis ? prosthesis_preset(o.seed)
                                                      : single_dof_preset(o.seed);
  if (o.runs > 0) g.runs = o.runs;
  if (o.trials_per_run > 0) g.trials_per_run = o.trials_per_run;
  if (o.dwell_s > 0) g.dwell_s = o.dwell_s;
  if (o.timeout_s > 0) g.timeout_s = o.timeout_s;
  return generate_schedule(g);  // validates: e.g. an odd --trials-per-run with origin targets
}

TaskNodeSettings task_node_settings(const TaskCliOptions& o, TacSchedule schedule) {
  TaskNodeSettings s = o.node;
  s.training_list = training_list(o, schedule);
  s.training = s.training || !o.training_schedule.empty();
  s.schedule = std::move(schedule);
  s.runner.device = parse_tac_device(o.device);
  if (s.info.session_id.empty())
    s.info.session_id = s.info.participant_id + "-" + bus::local_time_text("%Y%m%d-%H%M%S");
  if (s.results_dir.empty())
    s.results_dir = fmt::format("{}/{}/{}/{}-{}-{}", o.results_root, s.info.participant_id,
                                bus::local_time_text("%Y-%m-%d"), bus::local_time_text("%H%M%S"),
                                to_string(s.schedule.task), o.device);
  return s;
}

int run_task(const TaskCliOptions& o) {
  TacSchedule schedule = task_schedule(o);
  if (!o.write_schedule.empty()) {
    save_schedule(schedule, o.write_schedule);
    std::printf("forearm-task: wrote %s (%s)\n", o.write_schedule.c_str(),
                schedule_id(schedule).c_str());
    return 0;
  }
  const TaskNodeSettings s = task_node_settings(o, std::move(schedule));
  bus::install_shutdown_handler();
  std::fprintf(stderr, "forearm-task: %s with %s, schedule %s, results in %s%s\n",
               to_string(s.schedule.task), o.device.c_str(), schedule_id(s.schedule).c_str(),
               s.results_dir.c_str(),
               s.training    ? "; training first, until the conductor's Start test"
               : s.autostart ? ""
                             : "; waiting for the operator's Start");
  const TaskNodeReport r = run_task_node(s);
  if (s.training)
    std::printf(
        "forearm-task: training: targets placed %d, reached %d, %.1f s (not in the results)\n",
        r.training.placed, r.training.reached, r.training.duration_s());
  std::printf("forearm-task: %d trials (%d successes, %d timeouts, %d aborted)%s; results in %s\n",
              r.trials, r.successes, r.timeouts, r.aborted,
              r.done ? "" : ", stopped before the end", r.results_dir.c_str());
  return 0;
}

}  // namespace forearm::task

// forearm-task: the TAC task runner (thesis §5.5). Runs one task's schedule with one input
// device over the bus and writes the session's results as the trials happen. The options and
// the run are task/task_cli.hpp.

#include "bus/cli.hpp"
#include "task/task_cli.hpp"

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
  task::TaskCliOptions o;
  task::add_task_options(app, o);
  return bus::run_main(app, argc, argv, [&] { return task::run_task(o); });
}

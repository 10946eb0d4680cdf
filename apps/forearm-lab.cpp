// forearm-lab: runs one session — recorder, tracker, viz and source — into one session folder.

#include "bus/cli.hpp"
#include "lab/lab_cli.hpp"

using namespace forearm;

int main(int argc, char** argv) {
  CLI::App app{
      "forearm-lab: run one session (a study protocol, one TAC task, or the scripted demo) with "
      "recorder, tracker, viz and source into one session folder",
      "forearm-lab"};
  app.footer(
      "Examples:\n"
      "  forearm-lab --demo --session-root sessions\n"
      "  lcm-logplayer sessions/<folder>/session.lcmlog   # replay it onto the bus\n"
      "  forearm-lab --task cursor --device imu --participant P01 --group able-bodied --source "
      "hid\n"
      "      a TAC session (Table 5.1's cursor schedule) with the forearm IMU board: window and "
      "operator\n"
      "      panel; the panel's Start begins it; sessions/P01/<date>/<time>-cursor-imu/ holds log, "
      "tac/\n"
      "      results, manifest (with the source's kind and device ids)\n"
      "  forearm-lab --task cursor --source lsl --acquire-arg=--lsl-imu=\"name='ArmIMU'\"\n"
      "  forearm-lab --task cursor --source replay --acquire-arg=--replay=earlier/session.lcmlog\n"
      "  forearm-lab --task prosthesis --device mouse --source sim --runs 1 --trials-per-run 5 "
      "--autostart\n"
      "      a simulated sensor: the viz and the panel show a SIMULATED SENSOR banner\n"
      "  forearm-lab --task cursor --device emg4 --simulated-participant --runs 1 --trials-per-run "
      "6 --autostart\n"
      "  forearm-lab --protocol two-dof --participant P07 --group prosthesis-user "
      "--participant-info P07.json \\\n"
      "      --source hid\n"
      "      the thesis' two-DoF user test (§6.3.1) block by block: sEMG cursor and "
      "repositioning,\n"
      "      alignment, IMU cursor and repositioning, mouse; the panel's Start begins each block\n"
      "  forearm-lab --protocol two-dof --simulated-participant --participant SIM01 --group "
      "able-bodied \\\n"
      "      --runs 1 --trials-per-run 6 --autostart      # a shortened in-silico pilot\n"
      "  forearm-lab --protocol long-term --day 3 --participant P02 --source hid   # day 3 of "
      "§5.5.3\n"
      "  forearm-lab --write-protocol single-dof > my-protocol.json   # a preset to edit; then "
      "--protocol my-protocol.json\n"
      "  forearm-lab --task cursor --participant P01 --source lsl --lsl-out   # LabRecorder "
      "records forearm-setpoints,\n"
      "      forearm-orientation and forearm-markers with the lab's other LSL streams "
      "(docs/sessions.md)\n"
      "  forearm-lab --rig data/rigs/two-pc.toml --host display        # a rig across PCs "
      "(docs/rig.md):\n"
      "  forearm-lab --rig data/rigs/two-pc.toml --host acquisition --protocol two-dof "
      "--participant P07\n"
      "      the display PC's lab runs the viz the acquisition PC's lab asks for, until the "
      "session ends\n"
      "Protocol presets: two-dof (§5.5.1), single-dof (§5.5.2), long-term (§5.5.3).\n"
      "A task or protocol with a participant (no --simulated-participant) needs --source (or\n"
      "--acquire-arg=--source=KIND): nothing runs on a simulated sensor by accident.\n");
  lab::LabCliOptions options;
  options.settings.bin_dir = lab::executable_directory(argv[0]);
  lab::add_lab_options(app, options);
  return bus::run_main(app, argc, argv, [&] { return lab::run_lab_cli(options); });
}

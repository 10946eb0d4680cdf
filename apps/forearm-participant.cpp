// forearm-participant: the simulated participant on the bus, for sessions without anyone
// present: in CI, in the demo, and to pilot a protocol before recruiting. The options and
// the run are participant/participant_cli.hpp.

#include "bus/cli.hpp"
#include "participant/participant_cli.hpp"

using namespace forearm;

int main(int argc, char** argv) {
  CLI::App app{
      "forearm-participant: a simulated person doing the TAC tasks (reaction time, minimum-jerk "
      "submovements with Fitts' law durations and signal-dependent noise, corrections, the "
      "four-channel control's joint-by-joint strategy, learning over days). It watches "
      "TASK_STATE and the set-points like a person at the screen and acts through the device: "
      "the mouse (SETPOINT), the two sEMG electrodes (EMG, for forearm-track --scheme emg4), or "
      "the forearm with the IMU on it (IMU, for forearm-track's orientation control).",
      "forearm-participant"};
  app.footer(
      "Examples:\n"
      "  forearm-participant --device mouse &  forearm-task --task cursor --device mouse "
      "--autostart\n"
      "  forearm-participant --device imu --rate-hz 100 &  forearm-track &  forearm-task --device "
      "imu --autostart\n"
      "  forearm-participant --device emg4 --day 3 --seed 7 --participant-file "
      "data/participant/default.json\n"
      "      (seed 7 is one person of the population the file describes; --population-mean for its "
      "mean)\n"
      "  forearm-participant --device emg4 --group prosthesis-user   (prior four-channel practice; "
      "the mouse in the left hand)\n"
      "  forearm-lab --task cursor --device mouse --simulated-participant   (the lab starts it)\n"
      "  forearm-participant --group-study in-process.csv   (no bus: the in-process study of the "
      "thesis' design per group, for forearm-report --in-process)\n"
      "Parameters and their sources: data/participant/default.json (the compiled-in defaults).\n");
  participant::ParticipantCliOptions o;
  participant::add_participant_options(app, o);
  return bus::run_main(app, argc, argv, [&] { return participant::run_participant(o); });
}

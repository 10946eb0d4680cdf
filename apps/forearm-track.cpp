// forearm-track: orientation tracking and the orientation-based control law (thesis §5.3).
// The options and the run are tracker/track_cli.hpp.

#include "bus/cli.hpp"
#include "tracker/track_cli.hpp"

using namespace forearm;

int main(int argc, char** argv) {
  CLI::App app{
      "forearm-track: IMU orientation tracking and wrist set-points (thesis eq. 5.13-5.21)",
      "forearm-track"};
  app.footer(
      "Example:\n"
      "  forearm-acquire --duration 10 &\n"
      "  forearm-track --filter exact --gain 5\n"
      "  forearm-track --filter ekf --replay session.lcmlog --out orientation.csv\n"
      "  forearm-track --replay lab.xdf --xdf-stream name=ArmIMU --out orientation.csv\n"
      "  forearm-track --calibration calibration-FA055-0042.json\n"
      "  forearm-track --calibration-out today.json --calibration-poses 15   # then "
      "CALIBRATE_START\n"
      "Activate control with a CONTROL_CMD (forearm-viz: click in the window). A CONTROL_CMD\n"
      "CALIBRATE_START (forearm-viz: 'Calibrate' in the operator panel) starts the guided "
      "capture.\n");
  TrackCliOptions o;
  add_track_options(app, o);
  return bus::run_main(app, argc, argv, [&] { return run_track(o); });
}

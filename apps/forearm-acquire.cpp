// forearm-acquire: the one place where samples enter the system. Publishes IMU, IMU_TRUTH (the
// simulator's ground truth), EMG and ACQUIRE_STATUS. The options and the run are
// acquisition/acquire_cli.hpp.

#include "acquisition/acquire_cli.hpp"
#include "bus/cli.hpp"

using namespace forearm;

int main(int argc, char** argv) {
  CLI::App app{
      "forearm-acquire: publish IMU samples from a simulated forearm IMU, a USB HID IMU board, an "
      "LSL stream or a recording",
      "forearm-acquire"};
  app.footer(
      "Example:\n"
      "  forearm-acquire --rate 1000 --motion demo --duration 8\n"
      "  forearm-acquire --preset bmx055 --motion calibration --poses 20 --tremor-deg-s 1.7\n"
      "  forearm-acquire --list                                   # HID boards plugged in\n"
      "  forearm-acquire --source hid --duration 5 --silent-after 0.2   # any source ends at "
      "--duration\n"
      "  forearm-acquire --source hid --device 1209:A055 --hid-capture raw.hidcap\n"
      "  forearm-acquire --source hid --hid-replay raw.hidcap     # the same reports again\n"
      "  forearm-acquire --source serial --port /dev/ttyACM0      # docs/serial_protocol.md\n"
      "  forearm-acquire --source serial --port /dev/ttyUSB0 --baud 460800 --serial-format csv "
      "--csv-units deg/s,g\n"
      "  forearm-acquire --list --source lsl                      # LSL streams visible from here\n"
      "  forearm-acquire --source lsl --lsl-imu \"name='ArmIMU'\"   # a device's LSL app\n"
      "  forearm-acquire --source lsl --device-profile generic-imu --lsl-emg \"type='EMG'\"\n"
      "  forearm-acquire --replay session.lcmlog                  # a recorded session, in real "
      "time\n"
      "  forearm-acquire --replay rec.csv --speed 0               # a CSV, as fast as possible\n"
      "  forearm-acquire --replay session.lcmlog --replay-channel RIG2_IMU --channel-prefix SIM_\n"
      "  forearm-acquire --replay session.lcmlog --export-csv imu.csv   # the IMU channel to CSV\n"
      "  forearm-acquire --replay lab.xdf --xdf-stream name=ArmIMU       # a LabRecorder file's "
      "IMU\n"
      "  lcm-spy   # or forearm-track, to see the IMU channel\n");
  AcquireCliOptions o;
  add_acquire_options(app, o);
  return bus::run_main(app, argc, argv, [&] { return run_acquire(o); });
}

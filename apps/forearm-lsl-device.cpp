// forearm-lsl-device: an LSL device without the instrument. Streams IMU or sEMG samples as an
// LSL outlet, synthetic or from a recording, announced with the channel metadata, units, format,
// rate and chunking a real device's LSL app would use; it can go away and come back as a new
// outlet. For testing a rig (and forearm's LSL source) before the hardware is there.
// The device is tools/lsl_device.hpp, its options tools/lsl_device_cli.hpp.

#include "bus/cli.hpp"
#include "bus/shutdown.hpp"
#include "tools/lsl_device_cli.hpp"

using namespace forearm;

int main(int argc, char** argv) {
  CLI::App app{
      "forearm-lsl-device: stream IMU or sEMG samples as an LSL outlet (a device without the "
      "instrument)",
      "forearm-lsl-device"};
  app.footer(
      "The LSL config (LSLAPICFG) decides who sees the stream; for one machine see docs/lsl.md.\n"
      "Examples:\n"
      "  forearm-lsl-device --rate 1000 --duration 30                      # IMU, deg/s and g, "
      "double\n"
      "  forearm-lsl-device --format float32 --chunk 32 --gyro-unit rad/s --accel-unit m/s^2\n"
      "  forearm-lsl-device --replay rec.csv --name ArmIMU                 # a recording, at its "
      "own pace\n"
      "  forearm-lsl-device --type EMG --rate 1000 --emg-signal raw        # raw sEMG (profile "
      "generic-emg)\n"
      "  forearm-lsl-device --no-metadata                                  # needs "
      "--device-profile generic-imu\n"
      "  forearm-lsl-device --stop-after 3 --pause 2                       # goes away, returns as "
      "a new outlet\n"
      "  forearm-acquire --source lsl --lsl-imu \"name='ForearmLslIMU'\"     # and read it\n");
  LslDeviceCliOptions o;
  add_lsl_device_options(app, o);
  return bus::run_main(app, argc, argv, [&] {
    bus::install_shutdown_handler();
    return run_lsl_device(lsl_device_settings(o));
  });
}

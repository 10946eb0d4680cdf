// forearm-calibrate: offline accelerometer and gyro calibration from one recording of static
// poses joined by rotations (thesis §5.1, §6.2.1; Tedaldi et al. 2014). Reads an lcm-logger log,
// a CSV (t,ax,ay,az,gx,gy,gz[,temp_c]; s, m/s², rad/s, °C) or an XDF file's IMU stream; writes
// the calibration file (calibration/calibration_file.hpp) and a JSON summary; prints progress
// and the result.
// The run is tools/calibrate_tool.hpp, the options tools/calibrate_cli.hpp.

#include "bus/cli.hpp"
#include "tools/calibrate_cli.hpp"

using namespace forearm;

int main(int argc, char** argv) {
  CLI::App app{
      "Accelerometer and gyro calibration from a recording of static poses joined by rotations\n"
      "(thesis §5.1, eq. 5.1-5.3; Tedaldi et al. 2014). Hold the sensor still in 10 or more "
      "(better:\n"
      "~50) orientations for 2-4 s each, turning it about different axes in between.\n"
      "INPUT is an lcm-logger log (imu_sample_t on --channel), a CSV with columns\n"
      "t,ax,ay,az,gx,gy,gz[,temp_c] in s, m/s^2, rad/s, degC, or an XDF file (LabRecorder) with "
      "an\n"
      "IMU stream (--xdf-stream; channels by label gx..az with units, or --device-profile).\n\n"
      "Example:\n"
      "  forearm-calibrate session.lcmlog --g 9.8094 --out calib.json --summary summary.json\n"
      "  forearm-calibrate poses.xdf --xdf-stream name=ArmIMU --out calib.json",
      "forearm-calibrate"};
  CalibrateCliOptions o;
  add_calibrate_options(app, o);
  return bus::run_main(app, argc, argv,
                       [&] { return run_calibrate_tool(calibrate_tool_settings(o)); });
}
